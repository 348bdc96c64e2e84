/* pipelines/soft/span_lanes_avx2.h: the 8-lane type of the span kernels on AVX2 + FMA
 * (__m256; included by span_kernels.h when SB_SPAN_AVX2 is 1, in span_avx2.c only).
 * span_lanes_scalar.h is the same interface over plain structs; span_lanes.h says what
 * each operation does. */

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
    vf sgn_c =
        _mm256_castsi256_ps(_mm256_slli_epi32(_mm256_srli_epi32(_mm256_add_epi32(qi, _mm256_set1_epi32(1)), 1), 31));
    vf s1 = _mm256_blendv_ps(sr, cr, swap), c1 = _mm256_blendv_ps(cr, sr, swap);
    *s = _mm256_xor_ps(s1, sgn_s);
    *c = _mm256_xor_ps(c1, sgn_c);
}
static inline vf vdiv(vf a, vf b) { return _mm256_div_ps(a, b); }
/* a b rounded to float, never fused with the addition that uses it: GCC contracts a*b + c
 * into an FMA under its default -ffp-contract=fast, and the empty asm hides the product
 * from that pass (no instruction). Kernels that must give the scalar build's bits use it. */
static inline vf vmulr(vf a, vf b) {
    vf p = _mm256_mul_ps(a, b);
    __asm__("" : "+x"(p));
    return p;
}
static inline vf vsqrt(vf a) { return _mm256_sqrt_ps(a); }
static inline vm vor(vm a, vm b) { return _mm256_or_ps(a, b); }
/* r[i][j] <- r[j][i] */
static inline void vtranspose8(vf *r) {
    __m256 t0 = _mm256_unpacklo_ps(r[0], r[1]), t1 = _mm256_unpackhi_ps(r[0], r[1]);
    __m256 t2 = _mm256_unpacklo_ps(r[2], r[3]), t3 = _mm256_unpackhi_ps(r[2], r[3]);
    __m256 t4 = _mm256_unpacklo_ps(r[4], r[5]), t5 = _mm256_unpackhi_ps(r[4], r[5]);
    __m256 t6 = _mm256_unpacklo_ps(r[6], r[7]), t7 = _mm256_unpackhi_ps(r[6], r[7]);
    __m256 u0 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(1, 0, 1, 0));
    __m256 u1 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(3, 2, 3, 2));
    __m256 u2 = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(1, 0, 1, 0));
    __m256 u3 = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(3, 2, 3, 2));
    __m256 u4 = _mm256_shuffle_ps(t4, t6, _MM_SHUFFLE(1, 0, 1, 0));
    __m256 u5 = _mm256_shuffle_ps(t4, t6, _MM_SHUFFLE(3, 2, 3, 2));
    __m256 u6 = _mm256_shuffle_ps(t5, t7, _MM_SHUFFLE(1, 0, 1, 0));
    __m256 u7 = _mm256_shuffle_ps(t5, t7, _MM_SHUFFLE(3, 2, 3, 2));
    r[0] = _mm256_permute2f128_ps(u0, u4, 0x20);
    r[1] = _mm256_permute2f128_ps(u1, u5, 0x20);
    r[2] = _mm256_permute2f128_ps(u2, u6, 0x20);
    r[3] = _mm256_permute2f128_ps(u3, u7, 0x20);
    r[4] = _mm256_permute2f128_ps(u0, u4, 0x31);
    r[5] = _mm256_permute2f128_ps(u1, u5, 0x31);
    r[6] = _mm256_permute2f128_ps(u2, u6, 0x31);
    r[7] = _mm256_permute2f128_ps(u3, u7, 0x31);
}
/* x = m 2^e, m in [1, 2), for normal x > 0: the exponent field, and the mantissa under
 * the exponent of 1 (vpow01 scales denormals up first and masks out 0). */
static inline vf vfrexp1(vf x, vf *e) {
    __m256i b = _mm256_castps_si256(x);
    *e = _mm256_cvtepi32_ps(_mm256_sub_epi32(_mm256_srli_epi32(b, 23), _mm256_set1_epi32(127)));
    return _mm256_castsi256_ps(
        _mm256_or_si256(_mm256_and_si256(b, _mm256_set1_epi32(0x007fffff)), _mm256_set1_epi32(0x3f800000)));
}
/* 2^n for integer-valued n in [-126, 127], by the exponent field. */
static inline vf vpow2i(vf n) {
    __m256i e = _mm256_add_epi32(_mm256_cvtps_epi32(n), _mm256_set1_epi32(127));
    return _mm256_castsi256_ps(_mm256_slli_epi32(e, 23));
}
/* x^n per lane for an integer n >= 1 (vpowi, span_lanes.h), in double, 4 lanes a register. */
static inline vf vpowi(vf x, vf x0, unsigned n) {
    x = _mm256_andnot_ps(_mm256_cmp_ps(x, x0, _CMP_LT_OQ), x);
    __m256d b0 = _mm256_cvtps_pd(_mm256_castps256_ps128(x)), b1 = _mm256_cvtps_pd(_mm256_extractf128_ps(x, 1));
    /* The squarings of n's trailing zeros unrolled (n <= 1024 has at most 10): a shininess
     * such as 32 or 64 is then a straight run of products, without a loop's counting. */
    unsigned tz = (unsigned)__builtin_ctz(n);
    n >>= tz;
#define SB_SQ_                  \
    b0 = _mm256_mul_pd(b0, b0); \
    b1 = _mm256_mul_pd(b1, b1)
    switch (tz) {
    default:
        for (unsigned i = 10; i < tz; ++i) {
            SB_SQ_;
        }
        /* fall through */
    case 10: SB_SQ_; /* fall through */
    case 9: SB_SQ_;  /* fall through */
    case 8: SB_SQ_;  /* fall through */
    case 7: SB_SQ_;  /* fall through */
    case 6: SB_SQ_;  /* fall through */
    case 5: SB_SQ_;  /* fall through */
    case 4: SB_SQ_;  /* fall through */
    case 3: SB_SQ_;  /* fall through */
    case 2: SB_SQ_;  /* fall through */
    case 1: SB_SQ_;  /* fall through */
    case 0: break;
    }
#undef SB_SQ_
    __m256d r0 = b0, r1 = b1;
    while (n >>= 1) {
        b0 = _mm256_mul_pd(b0, b0);
        b1 = _mm256_mul_pd(b1, b1);
        if (n & 1u) {
            r0 = _mm256_mul_pd(r0, b0);
            r1 = _mm256_mul_pd(r1, b1);
        }
    }
    return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm256_cvtpd_ps(r0)), _mm256_cvtpd_ps(r1), 1);
}
#define SB_KERNELS sb_span_kernels_avx2
#define SB_KERNEL_NAME "avx2"
