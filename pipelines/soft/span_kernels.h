/* pipelines/soft/span_kernels.h: the span kernels of the four interpolants (SPEC §3)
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

#include "span.h"

#ifndef SB_SPAN_AVX2
#error "define SB_SPAN_AVX2 to 0 or 1"
#endif

/* ------------------------------------------------------------ the lane type */
#if SB_SPAN_AVX2
#include <immintrin.h>
typedef __m256 vf;
typedef __m256 vm; /* lane masks: all ones or all zeros */
static inline vf vset1(float a) { return _mm256_set1_ps(a); }
static inline vf vload(const float *p) { return _mm256_loadu_ps(p); }
static inline void vstore(float *p, vf v) { _mm256_storeu_ps(p, v); }
static inline vf vadd(vf a, vf b) { return _mm256_add_ps(a, b); }
static inline vf vsub(vf a, vf b) { return _mm256_sub_ps(a, b); }
static inline vf vmul(vf a, vf b) { return _mm256_mul_ps(a, b); }
static inline vf vfma(vf a, vf b, vf c) { return _mm256_fmadd_ps(a, b, c); }   /* a b + c */
static inline vf vfnma(vf a, vf b, vf c) { return _mm256_fnmadd_ps(a, b, c); } /* c - a b */
static inline vf vmax(vf a, vf b) { return _mm256_max_ps(a, b); }
static inline vf vmin(vf a, vf b) { return _mm256_min_ps(a, b); }
static inline vm vlt(vf a, vf b) { return _mm256_cmp_ps(a, b, _CMP_LT_OQ); }
static inline vm vand(vm a, vm b) { return _mm256_and_ps(a, b); }
static inline int vbits(vm m) { return _mm256_movemask_ps(m); }
static inline vf vsel(vm m, vf a, vf b) { return _mm256_blendv_ps(b, a, m); } /* m ? a : b */
static inline vf viota(void) { return _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7); }
static const int32_t sb_tail_table[16] = {-1, -1, -1, -1, -1, -1, -1, -1, 0, 0, 0, 0, 0, 0, 0, 0};
static inline vm vtail(int n) { /* lanes < n, 0 <= n <= 8 */
    return _mm256_castsi256_ps(_mm256_loadu_si256((const __m256i *)(sb_tail_table + 8 - n)));
}
static inline vf vmaskload(const float *p, vm m) { return _mm256_maskload_ps(p, _mm256_castps_si256(m)); }
static inline void vmaskstore(float *p, vm m, vf v) { _mm256_maskstore_ps(p, _mm256_castps_si256(m), v); }
/* 1/sqrt(x) to float accuracy: the 12-bit estimate and one Newton step,
 * y (3/2 - x/2 y^2); relative error about 2e-7 for normal x > 0. */
static inline vf vrsqrt(vf x) {
    vf y = _mm256_rsqrt_ps(x);
    return vmul(y, vfnma(vmul(x, vset1(0.5f)), vmul(y, y), vset1(1.5f)));
}
static inline vf vround(vf x) { return _mm256_round_ps(x, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC); }
/* The quadrant rule of vsincos: swap sin and cos where q is odd, negate by q's bits. */
static inline void vquadrant(vf q, vf sr, vf cr, vf *s, vf *c) {
    __m256i qi = _mm256_cvtps_epi32(q);
    vm swap = _mm256_castsi256_ps(_mm256_slli_epi32(qi, 31));
    vf sgn_s = _mm256_castsi256_ps(_mm256_slli_epi32(_mm256_srli_epi32(qi, 1), 31));
    vf sgn_c = _mm256_castsi256_ps(_mm256_slli_epi32(_mm256_srli_epi32(_mm256_add_epi32(qi, _mm256_set1_epi32(1)), 1), 31));
    vf s1 = _mm256_blendv_ps(sr, cr, swap), c1 = _mm256_blendv_ps(cr, sr, swap);
    *s = _mm256_xor_ps(s1, sgn_s);
    *c = _mm256_xor_ps(c1, sgn_c);
}
/* lanes 4..7 from b, 0..3 from a */
static inline vf vhigh_from(vf a, vf b) { return _mm256_blend_ps(a, b, 0xF0); }
static inline vf vbcast_lane(vf v, int l) { return _mm256_permutevar8x32_ps(v, _mm256_set1_epi32(l)); }
static inline vf vdup_low4(vf v) { return _mm256_permute2f128_ps(v, v, 0x00); }
static inline vf vsetr8(float a, float b, float c, float d, float e, float f, float g, float h) {
    return _mm256_setr_ps(a, b, c, d, e, f, g, h);
}
#define SB_KERNELS sb_span_kernels_avx2
#define SB_KERNEL_NAME "avx2"
#else
typedef struct vf { float v[8]; } vf;
typedef struct vm { int32_t v[8]; } vm;
#define SB_LANES(expr) for (int l_ = 0; l_ < 8; ++l_) expr
static inline vf vset1(float a) { vf r; SB_LANES(r.v[l_] = a); return r; }
static inline vf vload(const float *p) { vf r; memcpy(r.v, p, sizeof r.v); return r; }
static inline void vstore(float *p, vf v) { memcpy(p, v.v, sizeof v.v); }
static inline vf vadd(vf a, vf b) { vf r; SB_LANES(r.v[l_] = a.v[l_] + b.v[l_]); return r; }
static inline vf vsub(vf a, vf b) { vf r; SB_LANES(r.v[l_] = a.v[l_] - b.v[l_]); return r; }
static inline vf vmul(vf a, vf b) { vf r; SB_LANES(r.v[l_] = a.v[l_] * b.v[l_]); return r; }
static inline vf vfma(vf a, vf b, vf c) { vf r; SB_LANES(r.v[l_] = a.v[l_] * b.v[l_] + c.v[l_]); return r; }
static inline vf vfnma(vf a, vf b, vf c) { vf r; SB_LANES(r.v[l_] = c.v[l_] - a.v[l_] * b.v[l_]); return r; }
static inline vf vmax(vf a, vf b) { vf r; SB_LANES(r.v[l_] = b.v[l_] < a.v[l_] ? a.v[l_] : b.v[l_]); return r; }
static inline vf vmin(vf a, vf b) { vf r; SB_LANES(r.v[l_] = a.v[l_] < b.v[l_] ? a.v[l_] : b.v[l_]); return r; }
static inline vm vlt(vf a, vf b) { vm r; SB_LANES(r.v[l_] = a.v[l_] < b.v[l_] ? -1 : 0); return r; }
static inline vm vand(vm a, vm b) { vm r; SB_LANES(r.v[l_] = a.v[l_] & b.v[l_]); return r; }
static inline int vbits(vm m) { int b = 0; SB_LANES(b |= (m.v[l_] & 1) << l_); return b; }
static inline vf vsel(vm m, vf a, vf b) { vf r; SB_LANES(r.v[l_] = m.v[l_] ? a.v[l_] : b.v[l_]); return r; }
static inline vf viota(void) { vf r; SB_LANES(r.v[l_] = (float)l_); return r; }
static inline vm vtail(int n) { vm r; SB_LANES(r.v[l_] = l_ < n ? -1 : 0); return r; }
static inline vf vmaskload(const float *p, vm m) { vf r; SB_LANES(r.v[l_] = m.v[l_] ? p[l_] : 0.0f); return r; }
static inline void vmaskstore(float *p, vm m, vf v) { SB_LANES(if (m.v[l_]) p[l_] = v.v[l_]); }
static inline vf vrsqrt(vf x) { vf r; SB_LANES(r.v[l_] = 1.0f / sqrtf(x.v[l_])); return r; }
static inline vf vround(vf x) { vf r; SB_LANES(r.v[l_] = nearbyintf(x.v[l_])); return r; }
static inline void vquadrant(vf q, vf sr, vf cr, vf *s, vf *c) {
    for (int l = 0; l < 8; ++l) {
        int qi = (int)q.v[l];
        float s1 = (qi & 1) ? cr.v[l] : sr.v[l], c1 = (qi & 1) ? sr.v[l] : cr.v[l];
        s->v[l] = (qi & 2) ? -s1 : s1;
        c->v[l] = ((qi + 1) & 2) ? -c1 : c1;
    }
}
static inline vf vhigh_from(vf a, vf b) { vf r; SB_LANES(r.v[l_] = l_ < 4 ? a.v[l_] : b.v[l_]); return r; }
static inline vf vbcast_lane(vf v, int l) { return vset1(v.v[l]); }
static inline vf vdup_low4(vf v) { vf r; SB_LANES(r.v[l_] = v.v[l_ & 3]); return r; }
static inline vf vsetr8(float a, float b, float c, float d, float e, float f, float g, float h) {
    vf r = {{a, b, c, d, e, f, g, h}};
    return r;
}
#define SB_KERNELS sb_span_kernels_scalar
#define SB_KERNEL_NAME "scalar"
#endif

static inline vf vlane_fn(vf x, float (*fn)(float, float), float y) {
    float t[8];
    vstore(t, x);
    for (int l = 0; l < 8; ++l) t[l] = fn(t[l], y);
    return vload(t);
}

/* sin and cos for |x| < 2^14, to about 1 ulp: x = q pi/2 + r with a three-part
 * pi/2 (Cody and Waite), then the minimax polynomials of Cephes' sinf and cosf on
 * |r| <= pi/4. No libm call, no table. */
static inline void vsincos(vf x, vf *s, vf *c) {
    vf q = vround(vmul(x, vset1(0.63661977236758134f)));
    vf r = vfnma(q, vset1(1.5703125f), x);
    r = vfnma(q, vset1(4.837512969970703125e-4f), r);
    r = vfnma(q, vset1(7.54978995489188216e-8f), r);
    vf z = vmul(r, r);
    vf sp = vfma(vfma(vfma(vset1(-1.9515295891e-4f), z, vset1(8.3321608736e-3f)), z, vset1(-1.6666654611e-1f)),
                 vmul(z, r), r);
    vf cp = vfma(vfma(vset1(2.443315711809948e-5f), z, vset1(-1.388731625493765e-3f)), z,
                 vset1(4.166664568298827e-2f));
    cp = vfma(vmul(cp, z), z, vfnma(vset1(0.5f), z, vset1(1.0f)));
    vquadrant(q, sp, cp, s, c);
}

/* atan2(y, x) for y, x >= 0 (not both 0), to about 2 ulp (Cephes' atanf reduction
 * and polynomial). */
static inline float atan2_pos(float y, float x) {
    int swap = y > x;
    float t = swap ? x / y : y / x, off = 0.0f; /* t in [0, 1] */
    if (t > 0.41421356f) {
        t = (t - 1.0f) / (t + 1.0f);
        off = 0.78539816339744831f;
    }
    float z = t * t;
    float p = (((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z -
               3.33329491539e-1f) * z * t + t;
    float r = off + p;
    return swap ? 1.57079632679489662f - r : r;
}

/* ----------------------------------------------------------------- writing */

#define SB_SLOW(o) ((o)->skip || (o)->normals)

/* Depth test LESS and write of pixels p .. p+n-1 (1 <= n <= 8), no skip or normals. */
static inline void put_fast(const sb_span_out *o, int p, int n, vf z, vf sh) {
    vm m;
    if (n >= 8) {
        m = vlt(z, vload(o->depth + p));
    } else {
        vm t = vtail(n);
        m = vand(vlt(z, vmaskload(o->depth + p, t)), t);
    }
    vmaskstore(o->depth + p, m, z);
    vmaskstore(o->shade + p, m, sh);
}

/* The same with the skip mask and normals (not the timed path): near_bits are the
 * lanes that also get SB_SKIP_NEAR_OPPOSITE. */
static void put_slow(const sb_span_out *o, int p, int n, vf z, vf sh, const vf *nrm, int near_bits) {
    float zz[8], ss[8], nn[3][8];
    vstore(zz, z);
    vstore(ss, sh);
    if (nrm)
        for (int q = 0; q < 3; ++q) vstore(nn[q], nrm[q]);
    for (int l = 0; l < n && l < 8; ++l) {
        int i = p + l;
        float old = o->depth[i];
        if (zz[l] < old) {
            if (o->skip) {
                uint8_t b = (uint8_t)(o->bits | ((near_bits >> l) & 1 ? SB_SKIP_NEAR_OPPOSITE : 0));
                if (old < 1.0f && old - zz[l] < SB_DEPTH_TIE) b |= SB_SKIP_DEPTH_TIE;
                o->skip[i] = b;
            }
            o->depth[i] = zz[l];
            o->shade[i] = ss[l];
            if (o->normals && nrm)
                for (int q = 0; q < 3; ++q) o->normals[3 * (size_t)i + q] = nn[q][l];
        } else if (o->skip && zz[l] - old < SB_DEPTH_TIE) {
            o->skip[i] |= SB_SKIP_DEPTH_TIE;
        }
    }
}

/* SPEC §2 per lane; the terms whose coefficient is 0 are compiled out (kd, ks are
 * constants after inlining). The coefficients are broadcast once per span into locals:
 * read through the light pointer they would be reloaded after every store (a float
 * store may alias them). pow stays a libm call per lane: specular is not on the
 * fill-bound benchmark (PERFORMANCE.md). */
typedef struct shade_c {
    vf ka, kd, ks, zero;
    float shininess;
} shade_c;

static inline shade_c shade_setup(const sb_light_f *lt) {
    shade_c c = {vset1(lt->ka), vset1(lt->kd), vset1(lt->ks), vset1(0.0f), lt->shininess};
    return c;
}

static inline __attribute__((always_inline)) vf shade_v(const shade_c *sc, vf nl, vf nh,
                                                        const int kd, const int ks) {
    vf v = sc->ka;
    if (kd) v = vfma(sc->kd, vmax(nl, sc->zero), v);
    if (ks) v = vfma(sc->ks, vlane_fn(vmax(nh, sc->zero), powf, sc->shininess), v);
    return v;
}

/* -------------------------------------------------------------------- bare */

static void k_bare(const sb_span_out *o) {
    int n = o->i1 - o->i0;
    vf k = viota(), z0 = vset1(o->z0), dz = vset1(o->dz), one = vset1(1.0f), eight = vset1(8.0f);
    for (int c = 0; c < n; c += 8, k = vadd(k, eight)) {
        vf z = vfma(k, dz, z0);
        if (SB_SLOW(o)) put_slow(o, o->i0 + c, n - c, z, one, NULL, 0);
        else put_fast(o, o->i0 + c, n - c, z, one);
    }
}

/* ----------------------------------------------------------------- gouraud */

static void k_gouraud(const sb_span_out *o, const sb_gouraud_span *g) {
    int n = o->i1 - o->i0;
    vf k = viota(), z0 = vset1(o->z0), dz = vset1(o->dz), s0 = vset1(g->s0), ds = vset1(g->ds);
    vf eight = vset1(8.0f);
    if (!SB_SLOW(o)) {
        for (int c = 0; c < n; c += 8, k = vadd(k, eight))
            put_fast(o, o->i0 + c, n - c, vfma(k, dz, z0), vfma(k, ds, s0));
        return;
    }
    for (int c = 0; c < n; c += 8, k = vadd(k, eight)) {
        vf nrm[3];
        if (o->normals) { /* the normalized linear interpolation (SPEC §5) */
            vf l2 = vset1(0.0f);
            for (int q = 0; q < 3; ++q) {
                nrm[q] = vfma(k, vset1(g->dn[q]), vset1(g->n0[q]));
                l2 = vfma(nrm[q], nrm[q], l2);
            }
            vf inv = vrsqrt(vmax(l2, vset1(1e-30f)));
            for (int q = 0; q < 3; ++q) nrm[q] = vmul(nrm[q], inv);
        }
        put_slow(o, o->i0 + c, n - c, vfma(k, dz, z0), vfma(k, ds, s0), o->normals ? nrm : NULL, 0);
    }
}

/* ------------------------------------------------------------------- phong */

static inline __attribute__((always_inline)) void phong_loop(const sb_light_f *lt, const sb_span_out *o, const sb_phong_span *ps,
                              const int kd, const int ks, const int slow) {
    int n = o->i1 - o->i0;
    vf k = viota(), K = vset1(ps->K), eight = vset1(8.0f);
    vf z0 = vset1(o->z0), dz = vset1(o->dz);
    vf nl0 = vset1(ps->nl0), dnl = vset1(ps->dnl), nh0 = vset1(ps->nh0), dnh = vset1(ps->dnh);
    vf m = vset1(ps->m), cc = vset1(ps->c), f = vset1(ps->f);
    shade_c sc = shade_setup(lt);
    for (int c = 0; c < n; c += 8, k = vadd(k, eight)) {
        vf u = vsub(vsub(k, K), f); /* k - K is exact while |K| < 2^24 */
        vf len2 = vfma(vmul(cc, u), u, m);
        vf inv = vrsqrt(len2);
        vf nl = kd ? vmul(vfma(k, dnl, nl0), inv) : nl0;
        vf nh = ks ? vmul(vfma(k, dnh, nh0), inv) : nh0;
        vf sh = shade_v(&sc, nl, nh, kd, ks);
        vf z = vfma(k, dz, z0);
        int tail = n - c;
        int tiny = vbits(vand(vlt(len2, vset1(1e-12f)), vtail(tail < 8 ? tail : 8)));
        if (!slow && !tiny) {
            put_fast(o, o->i0 + c, tail, z, sh);
            continue;
        }
        /* The normals, the skip bits, and the project rule where |n|^2 < 1e-12: the
         * normal of the vertex with the largest barycentric weight (SPEC §3). */
        vf nrm[3];
        for (int q = 0; q < 3; ++q) nrm[q] = vmul(vfma(k, vset1(ps->dn[q]), vset1(ps->n0[q])), inv);
        if (tiny) {
            float s8[8], nn[3][8];
            vstore(s8, sh);
            for (int q = 0; q < 3; ++q) vstore(nn[q], nrm[q]);
            for (int l = 0; l < 8; ++l) {
                if (!((tiny >> l) & 1)) continue;
                float nv[3];
                ps->nearest(ps->nearest_ctx, o->i0 + c + l, nv);
                float a = nv[0] * lt->l[0] + nv[1] * lt->l[1] + nv[2] * lt->l[2];
                float b = nv[0] * lt->h[0] + nv[1] * lt->h[1] + nv[2] * lt->h[2];
                s8[l] = sb_shade_terms(lt, a, b);
                for (int q = 0; q < 3; ++q) nn[q][l] = nv[q];
            }
            sh = vload(s8);
            for (int q = 0; q < 3; ++q) nrm[q] = vload(nn[q]);
        }
        put_slow(o, o->i0 + c, tail, z, sh, nrm, vbits(vlt(len2, vset1(1e-6f))));
    }
}

static void k_phong(const sb_light_f *lt, const sb_span_out *o, const sb_phong_span *ps) {
    if (SB_SLOW(o)) phong_loop(lt, o, ps, lt->use_kd, lt->use_ks, 1);
    else if (lt->use_kd && !lt->use_ks) phong_loop(lt, o, ps, 1, 0, 0);
    else if (!lt->use_kd && lt->use_ks) phong_loop(lt, o, ps, 0, 1, 0);
    else if (lt->use_kd && lt->use_ks) phong_loop(lt, o, ps, 1, 1, 0);
    else phong_loop(lt, o, ps, 0, 0, 0);
}

/* ---------------------------------------------------------------------- ea */

/* The span of SPEC §3, N = slerp(a, b, s), s = (x - xl)/(xr - xl). With phi = s theta,
 *   slerp(a, b, s) = a cos(phi) + (b - a cos theta)/sin theta sin(phi),
 * so each channel (N.L, N.H, and the normal's components when asked) is a sinusoid
 * P cos(phi) + Q sin(phi) in the pixel index, with the step w = theta/(xr - xl).
 *
 * Barrera, Hast and Bengtsson (2004) step such a sinusoid by the Chebyshev recurrence;
 * here it runs in Reinsch's difference form, stable for small steps in float32,
 *   d[m+1] = d[m] + e[m],   e[m+1] = e[m] - kappa d[m+1],   kappa = 4 sin^2(4 w),
 * on 8 independent lanes that each step 8 pixels (8 w), so it vectorizes. Each lane
 * restarts every SB_EA_SPAN_ANCHOR pixels from its phase (cos phi, sin phi), which a
 * rotation by 64 w carries from anchor to anchor and a direct evaluation renews every
 * SB_EA_SPAN_RENEW anchors; the rounding of the recurrence and of the rotation then
 * stays bounded on spans of any length (measured by `shadebench stability`).
 *
 * The setup has no libm call: theta = 2 atan2(|a-b|, |a+b|) by a float polynomial, and
 * cos theta, sin theta from the same two lengths, so the sinusoid ends at b exactly
 * (up to rounding). Below theta = 1e-6 the span is the lerp (1-s) a + s b, with no
 * division by sin theta; beyond pi - 1e-3 it is the nearest endpoint (SPEC §3). */
#define SB_EA_SPAN_ANCHOR 64
#define SB_EA_SPAN_RENEW 16
#define SB_EA_LERP_THETA 1e-6f
#define SB_EA_CH 5 /* N.L, N.H, n.x, n.y, n.z */

typedef struct ea_setup {
    float P[SB_EA_CH], Q[SB_EA_CH]; /* the normal's channels (2..4) only on the slow path */
    float theta, cth, inv_sth;
    int lerp;
    double xl, inv_w;
} ea_setup;

/* Lane parameters s_j = (p + j + 1/2 - xl)/(xr - xl), j = 0..7, clamped to [0, 1]
 * (covered centres lie in the span up to rounding): s_0 in double, the steps in float. */
static inline vf ea_lane_s(const ea_setup *es, int p) {
    float s0 = (float)((p + 0.5 - es->xl) * es->inv_w);
    vf s = vfma(viota(), vset1((float)es->inv_w), vset1(s0));
    return vmin(vmax(s, vset1(0.0f)), vset1(1.0f));
}

/* The step constants of one span: kappa = 4 sin^2(4w) and sin(8w) for the lanes'
 * recurrence, and the rotation by 64 w that carries the lanes from anchor to anchor. */
typedef struct ea_steps {
    vf kap, eh, s8, c64, s64; /* eh = kappa/2 = 1 - cos(8w) */
} ea_steps;

/* The lanes' phases at pixel i0 (cos, sin of theta s_j) and, in the same evaluation,
 * sin and cos of 4w and 64w: lanes 0..3 take theta s_0..3, lanes 4 and 5 take 4w and
 * 64w, and lanes 4..7 of the phase are lanes 0..3 turned by 4w. */
static inline void ea_start(const ea_setup *es, int p, int n, vf *cph, vf *sph, ea_steps *st) {
    vf th = vset1(es->theta);
    vf ph = vmul(th, ea_lane_s(es, p));
    if (n <= 8) {
        vsincos(ph, sph, cph);
        return;
    }
    vf w = vset1((float)(es->theta * es->inv_w));
    vf s, c;
    vsincos(vhigh_from(ph, vmul(w, vsetr8(0, 0, 0, 0, 4, 64, 0, 0))), &s, &c);
    vf s4 = vbcast_lane(s, 4), c4 = vbcast_lane(c, 4);
    st->c64 = vbcast_lane(c, 5);
    st->s64 = vbcast_lane(s, 5);
    vf sl = vdup_low4(s), cl = vdup_low4(c); /* (c + i s) (c4 + i s4) */
    *cph = vhigh_from(c, vfnma(sl, s4, vmul(cl, c4)));
    *sph = vhigh_from(s, vfma(cl, s4, vmul(sl, c4)));
    vf s4s4 = vmul(s4, s4);
    st->kap = vmul(vset1(4.0f), s4s4);
    st->eh = vmul(vset1(2.0f), s4s4);
    st->s8 = vmul(vset1(2.0f), vmul(s4, c4));
}

/* Lane state of one channel P cos + Q sin: d = f(phi), e = f(phi + 8w) - f(phi), with
 * cos(8w) - 1 = -kappa/2 so that nothing cancels. */
#define EA_SEED(d, e, P, Q, cph, sph, ec, esn) \
    do {                                        \
        d = vfma(Q, sph, vmul(P, cph));         \
        e = vfma(Q, esn, vmul(P, ec));          \
    } while (0)

static inline __attribute__((always_inline)) void ea_loop(const sb_light_f *lt,
                                                          const sb_span_out *o,
                                                          const ea_setup *es, const int kd,
                                                          const int ks) {
    int n = o->i1 - o->i0;
    vf P0 = vset1(es->P[0]), Q0 = vset1(es->Q[0]), P1 = vset1(es->P[1]), Q1 = vset1(es->Q[1]);
    vf d0 = vset1(0.0f), e0 = d0, d1 = d0, e1 = d0;
    vf z0 = vset1(o->z0), dz = vset1(o->dz), k = viota(), eight = vset1(8.0f);
    shade_c sc = shade_setup(lt);
    float *depth = o->depth, *shade = o->shade;
    if (es->lerp) {
        /* theta < 1e-6: (1-s) a + s b, stepped by e = 8 (b - a)/(xr - xl) */
        vf lin = vset1(8.0f * (float)es->inv_w);
        for (int c = 0; c < n;) {
            vf s = ea_lane_s(es, o->i0 + c);
            if (kd) { d0 = vfma(Q0, s, P0); e0 = vmul(Q0, lin); }
            if (ks) { d1 = vfma(Q1, s, P1); e1 = vmul(Q1, lin); }
            int end = c + SB_EA_SPAN_ANCHOR < n ? c + SB_EA_SPAN_ANCHOR : n;
            for (; c < end; c += 8, k = vadd(k, eight)) {
                put_fast(o, o->i0 + c, n - c, vfma(k, dz, z0), shade_v(&sc, d0, d1, kd, ks));
                if (kd) d0 = vadd(d0, e0);
                if (ks) d1 = vadd(d1, e1);
            }
        }
        return;
    }
    vf cph, sph;
    ea_steps st = {vset1(0.0f), vset1(0.0f), vset1(0.0f), vset1(1.0f), vset1(0.0f)};
    ea_start(es, o->i0, n, &cph, &sph, &st);
    for (int a = 0, c = 0; c < n; ++a) {
        if (a > 0) { /* the next anchor: renew, or turn the phases by 64 w */
            if (a % SB_EA_SPAN_RENEW == 0) {
                vsincos(vmul(vset1(es->theta), ea_lane_s(es, o->i0 + c)), &sph, &cph);
            } else {
                vf c2 = vfnma(sph, st.s64, vmul(cph, st.c64));
                sph = vfma(cph, st.s64, vmul(sph, st.c64));
                cph = c2;
            }
        }
        vf ec = vfnma(st.eh, cph, vmul(vset1(-1.0f), vmul(st.s8, sph))); /* cos(phi+8w) - cos */
        vf esn = vfnma(st.eh, sph, vmul(st.s8, cph));                    /* sin(phi+8w) - sin */
        if (kd) EA_SEED(d0, e0, P0, Q0, cph, sph, ec, esn);
        if (ks) EA_SEED(d1, e1, P1, Q1, cph, sph, ec, esn);
        /* full chunks, then the masked tail */
        int end = c + SB_EA_SPAN_ANCHOR < n ? c + SB_EA_SPAN_ANCHOR : n;
        for (; c + 8 <= end; c += 8, k = vadd(k, eight)) {
            float *dp = depth + o->i0 + c;
            vf z = vfma(k, dz, z0);
            vm msk = vlt(z, vload(dp));
            vmaskstore(dp, msk, z);
            vmaskstore(shade + o->i0 + c, msk, shade_v(&sc, d0, d1, kd, ks));
            if (kd) { d0 = vadd(d0, e0); e0 = vfnma(st.kap, d0, e0); }
            if (ks) { d1 = vadd(d1, e1); e1 = vfnma(st.kap, d1, e1); }
        }
        if (c < end) {
            put_fast(o, o->i0 + c, end - c, vfma(k, dz, z0), shade_v(&sc, d0, d1, kd, ks));
            c = end;
        }
    }
}

/* The same recurrence for every channel, with the normals and the skip mask (not the
 * timed path; the values are those of ea_loop, channel by channel). */
static void ea_loop_slow(const sb_light_f *lt, const sb_span_out *o, ea_setup *es,
                         const float a[3], const float b[3]) {
    int n = o->i1 - o->i0;
    for (int q = 0; q < 3; ++q) {
        es->P[2 + q] = a[q];
        es->Q[2 + q] = es->lerp ? b[q] - a[q] : (b[q] - es->cth * a[q]) * es->inv_sth;
    }
    vf P[SB_EA_CH], Q[SB_EA_CH], d[SB_EA_CH], e[SB_EA_CH];
    for (int ch = 0; ch < SB_EA_CH; ++ch) {
        P[ch] = vset1(es->P[ch]);
        Q[ch] = vset1(es->Q[ch]);
        d[ch] = e[ch] = vset1(0.0f);
    }
    vf z0 = vset1(o->z0), dz = vset1(o->dz), k = viota(), eight = vset1(8.0f);
    vf cph, sph, lin = vset1(8.0f * (float)es->inv_w);
    shade_c sc = shade_setup(lt);
    ea_steps st = {vset1(0.0f), vset1(0.0f), vset1(0.0f), vset1(1.0f), vset1(0.0f)};
    if (!es->lerp) ea_start(es, o->i0, n, &cph, &sph, &st);
    for (int a = 0, c = 0; c < n; ++a) {
        if (es->lerp) {
            vf s = ea_lane_s(es, o->i0 + c);
            for (int ch = 0; ch < SB_EA_CH; ++ch) {
                d[ch] = vfma(Q[ch], s, P[ch]);
                e[ch] = vmul(Q[ch], lin);
            }
        } else {
            if (a > 0) {
                if (a % SB_EA_SPAN_RENEW == 0) {
                    vsincos(vmul(vset1(es->theta), ea_lane_s(es, o->i0 + c)), &sph, &cph);
                } else {
                    vf c2 = vfnma(sph, st.s64, vmul(cph, st.c64));
                    sph = vfma(cph, st.s64, vmul(sph, st.c64));
                    cph = c2;
                }
            }
            vf ec = vfnma(st.eh, cph, vmul(vset1(-1.0f), vmul(st.s8, sph)));
            vf esn = vfnma(st.eh, sph, vmul(st.s8, cph));
            for (int ch = 0; ch < SB_EA_CH; ++ch) EA_SEED(d[ch], e[ch], P[ch], Q[ch], cph, sph, ec, esn);
        }
        int end = c + SB_EA_SPAN_ANCHOR < n ? c + SB_EA_SPAN_ANCHOR : n;
        for (; c < end; c += 8, k = vadd(k, eight)) {
            vf sh = shade_v(&sc, d[0], d[1], lt->use_kd, lt->use_ks);
            put_slow(o, o->i0 + c, n - c, vfma(k, dz, z0), sh, o->normals ? d + 2 : NULL, 0);
            for (int ch = 0; ch < SB_EA_CH; ++ch) {
                d[ch] = vadd(d[ch], e[ch]);
                if (!es->lerp) e[ch] = vfnma(st.kap, d[ch], e[ch]);
            }
        }
    }
}

static void k_ea(const sb_light_f *lt, const float a[3], const float b[3], double xl, double xr,
                 const sb_span_out *o0) {
    sb_span_out o = *o0;
    float u2 = 0.0f, v2 = 0.0f;
    for (int q = 0; q < 3; ++q) {
        u2 += (a[q] - b[q]) * (a[q] - b[q]);
        v2 += (a[q] + b[q]) * (a[q] + b[q]);
    }
    float y = sqrtf(u2), x = sqrtf(v2);
    float theta = (y > 0.0f || x > 0.0f) ? 2.0f * atan2_pos(y, x) : 0.0f;
    if (theta > (float)SB_THETA_SKIP) o.bits |= SB_SKIP_NEAR_OPPOSITE;
    float dl[2] = {a[0] * lt->l[0] + a[1] * lt->l[1] + a[2] * lt->l[2],
                   a[0] * lt->h[0] + a[1] * lt->h[1] + a[2] * lt->h[2]};
    float dr[2] = {b[0] * lt->l[0] + b[1] * lt->l[1] + b[2] * lt->l[2],
                   b[0] * lt->h[0] + b[1] * lt->h[1] + b[2] * lt->h[2]};
    double wd = xr - xl, inv_w = wd > 0.0 ? 1.0 / wd : 0.0;
    if (theta > (float)SB_THETA_DEFINED) {
        /* Project rule beyond pi - 1e-3: the nearest endpoint, a for s < 1/2. */
        float shl = sb_shade_terms(lt, dl[0], dl[1]), shr = sb_shade_terms(lt, dr[0], dr[1]);
        for (int i = o.i0; i < o.i1; i += 8) {
            float sh[8], zz[8], nn[3][8];
            int m = o.i1 - i < 8 ? o.i1 - i : 8;
            for (int l = 0; l < 8; ++l) {
                int left = (i + l + 0.5 - xl) * inv_w < 0.5;
                sh[l] = left ? shl : shr;
                zz[l] = o.z0 + (float)(i + l - o.i0) * o.dz;
                for (int q = 0; q < 3; ++q) nn[q][l] = left ? a[q] : b[q];
            }
            vf nrm[3] = {vload(nn[0]), vload(nn[1]), vload(nn[2])};
            put_slow(&o, i, m, vload(zz), vload(sh), nrm, 0);
        }
        return;
    }
    ea_setup es;
    es.theta = theta;
    es.lerp = theta < SB_EA_LERP_THETA;
    es.xl = xl;
    es.inv_w = inv_w;
    float cth = 1.0f, inv_sth = 0.0f;
    if (!es.lerp) {
        cth = (v2 - u2) / (v2 + u2);          /* cos(2h), tan h = y/x */
        inv_sth = (v2 + u2) / (2.0f * x * y); /* 1/sin(2h) */
    }
    es.cth = cth;
    es.inv_sth = inv_sth;
    for (int ch = 0; ch < 2; ++ch) {
        es.P[ch] = dl[ch];
        es.Q[ch] = es.lerp ? dr[ch] - dl[ch] : (dr[ch] - cth * dl[ch]) * inv_sth;
    }
    int kd = lt->use_kd, ks = lt->use_ks;
    if (SB_SLOW(&o)) ea_loop_slow(lt, &o, &es, a, b);
    else if (kd && !ks) ea_loop(lt, &o, &es, 1, 0);
    else if (!kd && ks) ea_loop(lt, &o, &es, 0, 1);
    else if (kd && ks) ea_loop(lt, &o, &es, 1, 1);
    else ea_loop(lt, &o, &es, 0, 0);
}

const sb_span_kernels SB_KERNELS = {SB_KERNEL_NAME, k_bare, k_gouraud, k_phong, k_ea};
