/* pipelines/soft/span_lanes_scalar.h: the 8-lane type of the span kernels as plain
 * structs of 8 floats, one C loop per operation (included by span_kernels.h when
 * SB_SPAN_AVX2 is 0, in span_scalar.c, which is built without auto-vectorization).
 * span_lanes_avx2.h is the same interface over __m256. */
#include <math.h>
#include <stdint.h>
#include <string.h>

// Laid out by hand: one lane operation a line, as in span_lanes_avx2.h.
// clang-format off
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
static inline vf vdiv(vf a, vf b) { vf r; SB_LANES(r.v[l_] = a.v[l_] / b.v[l_]); return r; }
/* The scalar build has no FMA to contract into (built for baseline x86-64). */
static inline vf vmulr(vf a, vf b) { return vmul(a, b); }
static inline vf vsqrt(vf a) { vf r; SB_LANES(r.v[l_] = sqrtf(a.v[l_])); return r; }
static inline vm vor(vm a, vm b) { vm r; SB_LANES(r.v[l_] = a.v[l_] | b.v[l_]); return r; }
static inline void vtranspose8(vf *r) {
    for (int i = 0; i < 8; ++i)
        for (int j = i + 1; j < 8; ++j) {
            float t = r[i].v[j];
            r[i].v[j] = r[j].v[i];
            r[j].v[i] = t;
        }
}
static inline vf vfrexp1(vf x, vf *e) {
    vf m;
    for (int l = 0; l < 8; ++l) {
        uint32_t b;
        memcpy(&b, &x.v[l], sizeof b);
        e->v[l] = (float)((int32_t)(b >> 23) - 127);
        b = (b & 0x007fffffu) | 0x3f800000u;
        memcpy(&m.v[l], &b, sizeof b);
    }
    return m;
}
static inline vf vpow2i(vf n) {
    vf r;
    for (int l = 0; l < 8; ++l) {
        uint32_t b = (uint32_t)((int32_t)n.v[l] + 127) << 23;
        memcpy(&r.v[l], &b, sizeof b);
    }
    return r;
}
static inline vf vpowi(vf x, vf x0, unsigned n) {
    vf r;
    for (int l = 0; l < 8; ++l) {
        unsigned k = n;
        double b = x.v[l] < x0.v[l] ? 0.0 : (double)x.v[l];
        for (; !(k & 1u); k >>= 1) b = b * b;
        double p = b;
        while (k >>= 1) {
            b = b * b;
            if (k & 1u) p = p * b;
        }
        r.v[l] = (float)p;
    }
    return r;
}
// clang-format on
#define SB_KERNELS sb_span_kernels_scalar
#define SB_KERNEL_NAME "scalar"
