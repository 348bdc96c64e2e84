/* pipelines/soft/span_kernels.h: the span kernels of the interpolants (SPEC §3, issue 13)
 * and the bare depth loop, written once over an 8-lane vector type and built twice:
 * span_avx2.c (SB_SPAN_AVX2 = 1: __m256, compiled with -mavx2 -mfma) and span_scalar.c
 * (SB_SPAN_AVX2 = 0: plain loops over 8 floats, compiled without auto-vectorization).
 * The two builds compute the same formulas; they differ in rounding (FMA, rsqrt), and
 * both stay within 1e-4 of the float64 definitions (tests/soft/test_simd.cpp).
 *
 * Lane j of a chunk is pixel i0 + 8 m + j. Every value a pixel gets depends only on
 * the span's inputs and the pixel's position in it, so the image does not depend on
 * the thread count. Tails are written with masks, never past i1: the next row may
 * belong to another thread. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "gate_slowdown.h"
#include "span.h"
#include "span_lanes.h"
#include "span_math.h"
#include "span_write.h"
#include "span_bare.h"
#include "span_gouraud.h"
#include "span_phong.h"
#include "span_ea.h"
#include "span_poly.h"
#include "span_taylor.h"
#include "span_quadratic.h"

static void k_pow(const float *x, float s, float *out, int n, int form) {
    unsigned pn;
    float x0;
    sb_pow_plan(s, &pn, &x0);
    for (int i = 0; i < n; i += 8) {
        vm t = vtail(n - i < 8 ? n - i : 8);
        vf v = vmaskload(x + i, t), r;
        if (form == SB_POW_ROUNDED) r = vpow01r(v, vset1(s));
        else if (form == SB_POW_SHADE) r = spec_pow(v, vset1(s), vset1(x0), pn, 1);
        else r = vpow01(v, vset1(s));
        vmaskstore(out + i, t, r);
    }
}

const sb_span_kernels SB_KERNELS = {SB_KERNEL_NAME, k_bare,   k_gouraud,   k_phong, k_phong_tri,
                                    k_ea_rows,      k_taylor, k_quadratic, k_pow};
