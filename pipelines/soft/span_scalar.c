/* The span kernels' portable build: the same code over plain 8-float structs, compiled
 * without auto-vectorization, so that "scalar" is what runs (SB_SIMD=scalar forces it). */
#define SB_SPAN_AVX2 0
#include "span_kernels.h"
