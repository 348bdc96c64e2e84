/* pipelines/soft/span.h: the span kernels' interface (internal to the soft path).
 *
 * raster.c finds each row's pixels [i0, i1) exactly and sets up, in double, what a
 * span needs; the kernels (span_kernels.h, built twice: span_avx2.c with AVX2 + FMA,
 * span_scalar.c portable) do the per-pixel work 8 pixels at a time. Which build runs
 * is chosen once at run time (sb_span_kernels()). */
#ifndef SB_SPAN_H
#define SB_SPAN_H

#include <stdint.h>

#include "soft_internal.h"

/* One span of one row. Pointers are the row's pixel 0. */
typedef struct sb_span_out {
    float *depth, *shade;
    float *normals; /* 3 per pixel, or NULL */
    uint8_t *skip;  /* or NULL */
    int i0, i1;
    float z0, dz; /* depth at pixel i0, and per pixel */
    uint8_t bits; /* SB_SKIP_* bits of every pixel the span writes */
} sb_span_out;

/* gouraud: shade s0 + k ds at pixel i0 + k. */
typedef struct sb_gouraud_span {
    float s0, ds;
    const float *n0, *dn; /* for SB_SOFT_NORMALS only: n0 + k dn, normalized */
} sb_gouraud_span;

/* phong at pixel i0 + k, with u = k - K - f the distance from kc = K + f, the point of
 * the span nearest the minimum of |n|^2 (K an integer in [0, i1 - i0), |f| <= 1/2):
 * the linear normal n = nc + u dn, and
 *   N.L = (nlc + u dnl) / |n|,  N.H = (nhc + u dnh) / |n|,  |n|^2 = m + (c u + g2) u,
 * with nc, nlc, nhc, m = |nc|^2 the values at kc, c = |dn|^2 and g2 = 2 nc.dn: 0 where the
 * minimum lies inside the span, else of the sign of u on the whole span. Every term of
 * |n|^2 is >= 0, and everything is small where the normal is short, so the quotients keep
 * their relative precision there. `nearest` gives the project rule's normal where
 * |n|^2 < 1e-12. */
typedef struct sb_phong_span {
    float nlc, dnl, nhc, dnh;
    float m, c, K, f, g2;
    float nc[3], dn[3];
    void (*nearest)(const void *ctx, int i, float n[3]);
    const void *nearest_ctx;
} sb_phong_span;

/* phong on a whole triangle's rows of one block at once (issue 15): the path raster.c takes
 * for a triangle whose interpolated normal stays long (|n| >= 1/2 on it) and whose linear
 * functions change by at most 1 over its bounding box (tri_phong_pack, raster.c). On a real
 * mesh at 1024^2 most spans are 2 pixels wide, 4 rows a triangle, and one call a span left
 * 6 of 8 lanes idle and paid the call, the row's setup in double and the writes' masks
 * each time; this kernel packs the triangle's pixels, row after row, 8 to a chunk.
 * f[c] holds n's three channels, N.L and N.H (c = 0 .. 4), each as the value at the centre
 * of the origin pixel (ox, oy) and the steps per pixel in x and in y: at pixel (i, j) the
 * channel is f[c][0] + (i - ox) f[c][1] + (j - oy) f[c][2] (both offsets exact in float).
 * Depth is the span path's bit for bit: z0 + k dz at pixel i0 + k of each row. The
 * buffers are the frame's, pixel (i, j) at j width + i. */
typedef struct sb_phong_row {
    int j, i0, i1;
    float z0;
} sb_phong_row;
typedef struct sb_phong_tri {
    float f[5][3];
    float dz;
    int ox, oy, width;
    uint8_t bits;
    float *depth, *shade, *normals; /* normals: 3 per pixel, or NULL */
    uint8_t *skip;                  /* or NULL */
    const sb_phong_row *rows;
    int nrows;
} sb_phong_tri;

/* Four floats in one SSE register: the GCC/Clang vector extension, which the C path needs
 * (as it needs __builtin_cpu_supports for its dispatch); there is no plain-C fallback. */
typedef float sb_v4f __attribute__((vector_size(16)));

/* One EA span: the edge normals a (left) and b (right) at x = xl, xr; a[3], b[3] are
 * padding (a row is 8 floats, so a batch of 8 rows is one 8x8 transpose). */
typedef struct sb_ea_row {
    float a[4], b[4];
    double xl, xr;
    sb_span_out o;
} sb_ea_row;
#define SB_EA_BATCH 8
/* The ea kernel's lanes restart every SB_EA_SPAN_ANCHOR pixels from their phase, which a
 * rotation carries from anchor to anchor and a direct evaluation renews every
 * SB_EA_SPAN_RENEW anchors (span_ea.h). */
#define SB_EA_SPAN_ANCHOR 64
#define SB_EA_SPAN_RENEW 16
/* The float32 span kernel's lerp threshold: below it the ea span is (1-s) a + s b, within
 * theta^2/8 <= 1.3e-13 of the slerp, far under float32 rounding (6e-8). The kernel takes
 * theta, cos theta and 1/sin theta from the float squared lengths |a-b|^2, |a+b|^2, which
 * need theta well above float's underflow (1e-19), and the lerp needs theta under 6.9e-4
 * to stay within float rounding; 1e-6 keeps both margins wide. (The double references
 * switch at SB_LERP_THETA_F64 = 1e-9: between the two the kernel lerps where they slerp,
 * and tests/soft/test_ea_rules.cpp holds them together across both thresholds.) */
#define SB_LERP_THETA_SPAN_F32 1e-6f

/* taylor and quadratic (issue 13): each channel is a quadratic in the pixel index k = i - i0
 * (the row's cut of the triangle's polynomial, sb_poly2 in ../shading.h), written about the
 * span's middle pixel K = (i1 - i0 - 1)/2 (an integer, so u = k - K is exact in float):
 *   p(k) = c + (b + a u) u.
 * raster.c computes c, b, a per row in double; the kernels step p by forward differences,
 * restarting from this form every SB_POLY_SPAN_ANCHOR pixels (span_poly.h). */
typedef struct sb_poly_ch {
    float c, b, a;
} sb_poly_ch;
typedef struct sb_poly_span {
    sb_poly_ch ch[2]; /* taylor: kd times the N.L polynomial (kd >= 0 commutes with
                             max(0, .)), and the N.H polynomial; quadratic: ch[0], the shade */
    int K;
    const float *n0, *dn; /* for SB_SOFT_NORMALS only: n0 + k dn, normalized */
} sb_poly_span;
#define SB_POLY_SPAN_ANCHOR 64

/* The forms of the specular power: exp2(s log2 x) fused (vpow01) or with rounded products
 * (vpow01r, span_math.h), and the power the shading uses (spec_pow, span_write.h): vpowi
 * for an integer s in [1, SB_POW_INT_MAX], vpow01 otherwise. */
enum { SB_POW_FUSED = 0, SB_POW_ROUNDED = 1, SB_POW_SHADE = 2 };

typedef struct sb_span_kernels {
    const char *name;
    void (*bare)(const sb_span_out *o);
    void (*gouraud)(const sb_span_out *o, const sb_gouraud_span *g);
    void (*phong)(const sb_light_f *lt, const sb_span_out *o, const sb_phong_span *p);
    /* phong_tri: phong on the rows of one triangle (sb_phong_tri). */
    void (*phong_tri)(const sb_light_f *lt, const sb_phong_tri *p);
    /* ea: shade(slerp(a, b, s)), s = (x - xl)/(xr - xl) at pixel centres (SPEC §3), for
     * 1 <= count <= SB_EA_BATCH spans; each span's result does not depend on the others. */
    void (*ea)(const sb_light_f *lt, const sb_ea_row *rows, int count);
    /* taylor: ka + max(0, kd pl) + ks min(1, max(0, ph))^shininess (sb_taylor_shade) of the
     * two channels; quadratic: the channel itself, unclamped. A channel whose lighting term
     * does not run is not read. */
    void (*taylor)(const sb_light_f *lt, const sb_span_out *o, const sb_poly_span *p);
    void (*quadratic)(const sb_span_out *o, const sb_poly_span *p);
    /* out[i] = x[i]^s, 0 <= i < n, by one of the kernels' specular powers (SB_POW_*), for
     * tests/soft/test_pow.cpp. */
    void (*pow)(const float *x, float s, float *out, int n, int form);
} sb_span_kernels;

extern const sb_span_kernels sb_span_kernels_avx2;
extern const sb_span_kernels sb_span_kernels_scalar;
/* The kernels in use: AVX2 when the CPU has AVX2 and FMA and SB_SIMD is not "scalar". */
const sb_span_kernels *sb_span_kernels_get(void);

#endif
