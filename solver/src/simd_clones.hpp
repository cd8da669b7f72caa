#pragma once
// Function multiversioning for the solver's dense kernels (internal to solver/src).
//
// QUADMPC_SOLVER_CLONES compiles a function for the baseline x86-64 and again for x86-64-v3
// (AVX2, FMA); the loader picks the clone by the CPU's features, so a portable binary built
// without -march flags still runs the wide vectors where they exist. The v3 clone is named by ISA
// level, which is tested by features (a CPU-model name such as "haswell" would not be chosen on
// later cores). Only code inlined into the function follows the clone's target: the helpers the
// kernels are made of are forced inline (QUADMPC_SOLVER_INLINE), and Eigen calls that stay out of
// line run the baseline code.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 12 && \
    !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define QUADMPC_SOLVER_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define QUADMPC_SOLVER_CLONES
#endif

#if defined(__GNUC__)
#define QUADMPC_SOLVER_INLINE [[gnu::always_inline]] inline
#else
#define QUADMPC_SOLVER_INLINE inline
#endif
