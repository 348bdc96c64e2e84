/* The span kernels built for AVX2 + FMA (this file alone is compiled with -mavx2 -mfma;
 * it runs only where sb_span_kernels_get() found both). */
#define SB_SPAN_AVX2 1
#include "span_kernels.h"
