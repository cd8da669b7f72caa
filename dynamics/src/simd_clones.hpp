#pragma once
// Function multiversioning for the hot loops (internal to dynamics/).
//
// QUADMPC_SIMD_CLONES builds a function twice, for the baseline x86-64 and for x86-64-v3 (AVX2,
// FMA), and the CPU picks at load time: portable binaries, without -march flags, that use the
// wider vectors and fused multiply-adds where the machine has them. The clone is named by ISA
// level, which the dispatcher tests by CPU features; an "arch=haswell" clone is dispatched on the
// CPU model instead and never runs on later cores (on Skylake and up it took the baseline path).
//
// Code inlined into such a function is compiled for the clone's target; a callee left out of
// line is built for the baseline only. QUADMPC_INLINE forces the inlining of the small helpers
// the clones are made of.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 12 && \
    !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define QUADMPC_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define QUADMPC_SIMD_CLONES
#endif

#if defined(__GNUC__)
#define QUADMPC_INLINE [[gnu::always_inline]] inline
#define QUADMPC_INLINE_LAMBDA __attribute__((always_inline))  // after a lambda's parameters
#else
#define QUADMPC_INLINE inline
#define QUADMPC_INLINE_LAMBDA
#endif

// Whether nine Packs (dense_rows.hpp) of accumulators fit in the vector registers with room to
// spare: AVX2's sixteen 256-bit registers hold them, SSE2's sixteen 128-bit ones only eight
// (the baseline x86-64 clone, run on CPUs without AVX2, would spill); AArch64 has thirty-two
// 128-bit registers. A run-time test, since a clone's target is not visible to the
// preprocessor; it reads one word that the clones' dispatch has already set.
QUADMPC_INLINE bool nineAccumulatorPacksFit() {
#if defined(__x86_64__) && defined(__GNUC__)
  return __builtin_cpu_supports("avx2");
#else
  return true;
#endif
}
