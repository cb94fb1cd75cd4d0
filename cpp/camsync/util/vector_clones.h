// CAMSYNC_VECTOR_CLONES before a hot function's definition compiles it twice, everything it calls
// inlined: for the baseline x86-64 and for x86-64-v3 (AVX2 and FMA: twice the vector width),
// and the dynamic loader picks the version the CPU runs (GNU ifunc). Elsewhere: the baseline only.
//
// The RANSAC scoring and the detector's per-frame steps (the downscaling, the background mixture)
// are cloned. The solvers are not: FMA changes their rounding, and the
// 8-point F+beta solver's instances near a rank drop of its pencil are sensitive to it (one of
// tests/test_solvers.py's loses its solution); a clone with AVX2 but no FMA keeps the rounding
// but saves only 9 % of that solver's instructions (callgrind).
#pragma once

#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 12
#define CAMSYNC_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v3", "default"), flatten))
#else
#define CAMSYNC_VECTOR_CLONES
#endif
