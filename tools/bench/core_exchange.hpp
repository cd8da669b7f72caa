#pragma once
// How fast this machine's cores hand data to each other: two threads take turns writing half of
// a 36 × 36 matrix of doubles (10 KB, a quadruped's value Hessian) and reading all of it, as the
// parallel backward pass does every knot. The parallel Riccati's gain over the serial pass
// depends on it more than on the cores' speed: a VM's two vCPUs measured 2.2 µs a round on one
// placement and 4.9 µs on another, and the pass was 1.5× and 1.05–1.2× faster than serial.
namespace quadmpc::bench {

// Median wall time of one round (both halves exchanged), in microseconds.
double coreExchangeMicroseconds(int rounds);

}  // namespace quadmpc::bench
