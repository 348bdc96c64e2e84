/* pipelines/soft/span_ea.h: the EA span kernel (SPEC §3, after Barrera, Hast and
 * Bengtsson 2004): per-span setup 8 rows at a time, then the per-pixel recurrence. */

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
 * (up to rounding). Below theta = SB_LERP_THETA_SPAN_F32 (1e-6, span.h) the span is the lerp (1-s) a + s b, with no
 * division by sin theta; beyond pi - 1e-3 it is the nearest endpoint (SPEC §3). */

/* One batch's per-span constants, one row per element (k_ea_rows), and the rows'
 * pixel-lane phases. */
typedef struct ea_batch {
    vf C[8], S[8];
    float P0[8], P1[8], Q0[8], Q1[8], kap[8], eh[8], s8[8];
    float theta[8], cth[8], isth[8], c64[8], s64[8];
    double inv_w[8];
} ea_batch;

/* Lane parameters s_j = (p + j + 1/2 - xl)/(xr - xl), j = 0..7, clamped to [0, 1]
 * (covered centres lie in the span up to rounding): s_0 in double, the steps in float. */
static inline vf ea_lane_s(double xl, double inv_w, int p) {
    float s0 = (float)((p + 0.5 - xl) * inv_w);
    vf s = vfma(viota(), vset1((float)inv_w), vset1(s0));
    return vmin(vmax(s, vset1(0.0f)), vset1(1.0f));
}

/* Lane state of one channel P cos + Q sin: d = f(phi), e = f(phi + 8w) - f(phi), with
 * cos(8w) - 1 = -kappa/2 so that nothing cancels. */
#define EA_SEED(d, e, P, Q, cph, sph, ec, esn) \
    do {                                       \
        d = vfma(Q, sph, vmul(P, cph));        \
        e = vfma(Q, esn, vmul(P, ec));         \
    } while (0)
/* The lerp's lane state: d = P + Q s, e = 8 Q/(xr - xl) (P = a, Q = b - a per channel). */
#define EA_SEED_LERP(d, e, P, Q, s, lin) \
    do {                                 \
        d = vfma(Q, s, P);               \
        e = vmul(Q, lin);                \
    } while (0)
/* One step of 8 pixels: Reinsch's d += e, e -= kappa d; the lerp only adds. */
#define EA_STEP(d, e, kap, lerp)           \
    do {                                   \
        d = vadd(d, e);                    \
        if (!(lerp)) e = vfnma(kap, d, e); \
    } while (0)

/* The per-pixel work of EA (SPEC §3), written once: the channels' sinusoids stepped by the
 * recurrence above from the row's lane phases bt->C[r], bt->S[r], shaded (SPEC §2),
 * depth-tested and written. Every call passes the flags as constants, and each flag
 * removes code rather than adding a branch per pixel, so the variants are this one loop:
 *   kd, ks  the lighting terms that run, and so the channels N.L, N.H stepped (slow:
 *           both channels run, and kd, ks are read at run time);
 *   slow    the normals (three more channels) and the skip mask are written (put_slow):
 *           not the timed path;
 *   lerp    theta < SB_LERP_THETA_SPAN_F32: the lerp (1-s) a + s b, stepped linearly (may be a
 *           run-time value: it is tested once per anchor);
 *   renew   the span may reach SB_EA_SPAN_RENEW anchors (longer than 1024 px): there the
 *           phases are evaluated afresh. The timed path of shorter spans compiles it out.
 * The values of a pixel do not depend on the flags other than lerp: a channel's operations
 * are the same in every variant (tests/soft/test_ea_rules.cpp holds them bit for bit). */
static inline __attribute__((always_inline)) void ea_pixels(const sb_light_f *lt, const sb_span_out *o,
                                                            const sb_ea_row *R, const ea_batch *bt, int r, const int kd,
                                                            const int ks, const int slow, const int lerp,
                                                            const int renew) {
    const int on0 = slow || kd, on1 = slow || ks; /* N.L, N.H */
    int n = o->i1 - o->i0;
    vf cph = bt->C[r], sph = bt->S[r];
    vf eh = vset1(bt->eh[r]), s8 = vset1(bt->s8[r]), kap = vset1(bt->kap[r]);
    vf P0 = vset1(bt->P0[r]), Q0 = vset1(bt->Q0[r]), P1 = vset1(bt->P1[r]), Q1 = vset1(bt->Q1[r]);
    vf d0 = vset1(0.0f), e0 = d0, d1 = d0, e1 = d0;
    vf Pn[3], Qn[3], dn[3], en[3]; /* the normal's channels (slow only) */
    if (slow) {
        float cth = bt->cth[r], inv_sth = bt->isth[r];
        for (int q = 0; q < 3; ++q) {
            Pn[q] = vset1(R->a[q]);
            Qn[q] = vset1(lerp ? R->b[q] - R->a[q] : (R->b[q] - cth * R->a[q]) * inv_sth);
            dn[q] = en[q] = d0;
        }
    }
    vf z0 = vset1(o->z0), dz = vset1(o->dz), k = viota(), eight = vset1(8.0f);
    vf lin = vset1(8.0f * (float)bt->inv_w[r]);
    shade_c sc = shade_setup(lt);
    float *depth = o->depth + o->i0, *shade = o->shade + o->i0;
    for (int anchor = 0, c = 0;;) {
        if (lerp) { /* the lanes' state at pixel c */
            vf s = ea_lane_s(R->xl, bt->inv_w[r], o->i0 + c);
            if (on0) EA_SEED_LERP(d0, e0, P0, Q0, s, lin);
            if (on1) EA_SEED_LERP(d1, e1, P1, Q1, s, lin);
            if (slow)
                for (int q = 0; q < 3; ++q) EA_SEED_LERP(dn[q], en[q], Pn[q], Qn[q], s, lin);
        } else {
            vf ec = vfnma(eh, cph, vmul(vset1(-1.0f), vmul(s8, sph))); /* cos(phi+8w) - cos */
            vf esn = vfnma(eh, sph, vmul(s8, cph));                    /* sin(phi+8w) - sin */
            if (on0) EA_SEED(d0, e0, P0, Q0, cph, sph, ec, esn);
            if (on1) EA_SEED(d1, e1, P1, Q1, cph, sph, ec, esn);
            if (slow)
                for (int q = 0; q < 3; ++q) EA_SEED(dn[q], en[q], Pn[q], Qn[q], cph, sph, ec, esn);
        }
        int end = c + SB_EA_SPAN_ANCHOR < n ? c + SB_EA_SPAN_ANCHOR : n;
        if (slow) {
            for (; c < end; c += 8, k = vadd(k, eight)) {
                put_slow(o, o->i0 + c, n - c, vfma(k, dz, z0), shade_v(&sc, d0, d1, kd, ks), o->normals ? dn : NULL, 0);
                EA_STEP(d0, e0, kap, lerp);
                EA_STEP(d1, e1, kap, lerp);
                for (int q = 0; q < 3; ++q) EA_STEP(dn[q], en[q], kap, lerp);
            }
        } else { /* full chunks, then the masked tail */
            for (; c + 8 <= end; c += 8, k = vadd(k, eight)) {
                vf z = vfma(k, dz, z0);
                vm msk = vlt(z, vload(depth + c));
                vmaskstore(depth + c, msk, z);
                vmaskstore(shade + c, msk, shade_v(&sc, d0, d1, kd, ks));
                if (on0) EA_STEP(d0, e0, kap, lerp);
                if (on1) EA_STEP(d1, e1, kap, lerp);
            }
            if (c < end) {
                put_fast(o, o->i0 + c, end - c, vfma(k, dz, z0), shade_v(&sc, d0, d1, kd, ks));
                c = end;
            }
        }
        if (c >= n) return;
        if (lerp) continue;
        /* the next anchor: renew, or turn the phases by 64 w */
        if (renew && ++anchor % SB_EA_SPAN_RENEW == 0) {
            vsincos(vmul(vset1(bt->theta[r]), ea_lane_s(R->xl, bt->inv_w[r], o->i0 + c)), &sph, &cph);
        } else {
            vf c64 = vset1(bt->c64[r]), s64 = vset1(bt->s64[r]);
            vf c2 = vfnma(sph, s64, vmul(cph, c64));
            sph = vfma(cph, s64, vmul(sph, c64));
            cph = c2;
        }
    }
}

/* A span of the timed path that is longer than SB_EA_SPAN_ANCHOR * SB_EA_SPAN_RENEW px or
 * the lerp, out of line (rare; it would cost the short spans' loop its registers). */
static __attribute__((noinline)) void ea_long(const sb_light_f *lt, const sb_ea_row *R, const ea_batch *bt, int r,
                                              int kd, int ks) {
    const sb_span_out *o = &R->o;
    int lerp = bt->theta[r] < SB_LERP_THETA_SPAN_F32;
    if (kd && !ks) ea_pixels(lt, o, R, bt, r, 1, 0, 0, lerp, 1);
    else if (!kd && ks) ea_pixels(lt, o, R, bt, r, 0, 1, 0, lerp, 1);
    else if (kd && ks) ea_pixels(lt, o, R, bt, r, 1, 1, 0, lerp, 1);
    else ea_pixels(lt, o, R, bt, r, 0, 0, 0, lerp, 1);
}

/* The timed path of a batch (no skip mask or normals, theta <= pi - 1e-3), one tight loop
 * kept out of line: inlined into k_ea_rows, the rows' constants were spilled and reloaded
 * (about 100 instructions per span). Draws rows r, r + 1, ... and returns the first it
 * leaves to the general path (or count). */
#define SB_EA_SHORT(name, kd, ks)                                                                                     \
    static __attribute__((noinline)) int name(const sb_light_f *lt, const sb_ea_row *rows, const ea_batch *bt, int r, \
                                              int count) {                                                            \
        for (; r < count; ++r) {                                                                                      \
            const sb_ea_row *R = &rows[r];                                                                            \
            float th = bt->theta[r];                                                                                  \
            if (SB_SLOW(&R->o) || !(th <= (float)SB_THETA_DEFINED)) {                                                 \
                return r;                                                                                             \
            } else if (R->o.i1 - R->o.i0 <= SB_EA_SPAN_ANCHOR * SB_EA_SPAN_RENEW && th >= SB_LERP_THETA_SPAN_F32) {   \
                ea_pixels(lt, &R->o, R, bt, r, kd, ks, 0, 0, 0);                                                      \
            } else {                                                                                                  \
                ea_long(lt, R, bt, r, kd, ks);                                                                        \
            }                                                                                                         \
        }                                                                                                             \
        return count;                                                                                                 \
    }
SB_EA_SHORT(ea_short_00, 0, 0)
SB_EA_SHORT(ea_short_10, 1, 0)
SB_EA_SHORT(ea_short_01, 0, 1)
SB_EA_SHORT(ea_short_11, 1, 1)

/* A row the timed path leaves (skip mask or normals, beyond pi - 1e-3), out of line so
 * that the batch setup keeps its registers. */
static __attribute__((noinline)) void ea_rest(const sb_light_f *lt, const sb_ea_row *rows, const ea_batch *bt, int r) {
    const float *f_theta = bt->theta, *f_P0 = bt->P0, *f_P1 = bt->P1;
    const double *inv_w = bt->inv_w;
    int kd = lt->use_kd, ks = lt->use_ks;
    const sb_ea_row *R = &rows[r];
    float th = f_theta[r];
    sb_span_out o = R->o;
    if (th > (float)SB_THETA_SKIP) o.bits |= SB_SKIP_NEAR_OPPOSITE;
    if (th > (float)SB_THETA_DEFINED) {
        /* Project rule beyond pi - 1e-3: the nearest endpoint, a for s < 1/2. */
        float shl = sb_shade_terms(lt, f_P0[r], f_P1[r]);
        float shr = sb_shade_terms(lt, R->b[0] * lt->l[0] + R->b[1] * lt->l[1] + R->b[2] * lt->l[2],
                                   R->b[0] * lt->h[0] + R->b[1] * lt->h[1] + R->b[2] * lt->h[2]);
        for (int i = o.i0; i < o.i1; i += 8) {
            float sh[8], zz[8], nn[3][8];
            int m = o.i1 - i < 8 ? o.i1 - i : 8;
            for (int l = 0; l < 8; ++l) {
                int left = (i + l + 0.5 - R->xl) * inv_w[r] < 0.5;
                sh[l] = left ? shl : shr;
                zz[l] = o.z0 + (float)(i + l - o.i0) * o.dz;
                for (int q = 0; q < 3; ++q) nn[q][l] = left ? R->a[q] : R->b[q];
            }
            vf nrm[3] = {vload(nn[0]), vload(nn[1]), vload(nn[2])};
            put_slow(&o, i, m, vload(zz), vload(sh), nrm, 0);
        }
        return;
    }
    if (!SB_SLOW(&o)) ea_long(lt, R, bt, r, kd, ks); /* theta is NaN: no skip bits to add */
    else if (th < SB_LERP_THETA_SPAN_F32) ea_pixels(lt, &o, R, bt, r, kd, ks, 1, 1, 1);
    else ea_pixels(lt, &o, R, bt, r, kd, ks, 1, 0, 1);
}

/* Up to 8 spans (rows) at once: the per-span setup runs with one row per lane, so its
 * divisions, atan2 and sincos cost an eighth each (the setup is what EA pays per
 * scanline, issue 8). Each lane's arithmetic is its own, so a span's values do not
 * depend on which rows share its batch. Then each row's lanes (pixels) are seeded:
 * phase phi0 + j w for j = 0..7 as (cos phi0, sin phi0) turned by w, 2w, 4w and their
 * products, transposed from row-lanes to pixel-lanes. */
static void k_ea_rows(const sb_light_f *lt, const sb_ea_row *rows, int count) {
    float s0[8], iw[8];
    ea_batch bt;
    double *inv_w = bt.inv_w;
    vf A[8]; /* row r's a[0..3], b[0..3], transposed to one channel per vector */
    double xl[8], xr[8], p0[8];
    for (int r = 0; r < 8; ++r) {
        const sb_ea_row *R = &rows[r < count ? r : 0];
        A[r] = vload(R->a);
        xl[r] = R->xl;
        xr[r] = R->xr;
        p0[r] = R->o.i0 + 0.5;
    }
#if SB_SPAN_AVX2 /* the same IEEE operations, 4 doubles at a time */
    for (int h = 0; h < 8; h += 4) {
        __m256d vl = _mm256_loadu_pd(xl + h), wd = _mm256_sub_pd(_mm256_loadu_pd(xr + h), vl);
        __m256d zd = _mm256_setzero_pd(), od = _mm256_set1_pd(1.0);
        __m256d iv = _mm256_and_pd(_mm256_div_pd(od, wd), _mm256_cmp_pd(zd, wd, _CMP_LT_OQ));
        _mm256_storeu_pd(inv_w + h, iv);
        __m256d v = _mm256_mul_pd(_mm256_sub_pd(_mm256_loadu_pd(p0 + h), vl), iv);
        v = _mm256_blendv_pd(v, zd, _mm256_cmp_pd(v, zd, _CMP_LT_OQ));
        v = _mm256_blendv_pd(v, od, _mm256_cmp_pd(od, v, _CMP_LT_OQ));
        _mm_storeu_ps(s0 + h, _mm256_cvtpd_ps(v));
        _mm_storeu_ps(iw + h, _mm256_cvtpd_ps(iv));
    }
#else
    for (int r = 0; r < 8; ++r) {
        double wd = xr[r] - xl[r];
        inv_w[r] = wd > 0.0 ? 1.0 / wd : 0.0;
        double v = (p0[r] - xl[r]) * inv_w[r];
        v = v < 0.0 ? 0.0 : v;
        v = v > 1.0 ? 1.0 : v;
        s0[r] = (float)v;
        iw[r] = (float)inv_w[r];
    }
#endif
    vtranspose8(A);
    vf ax = A[0], ay = A[1], az = A[2];
    vf bx = A[4], by = A[5], bz = A[6];
    vf dx = vsub(ax, bx), dy = vsub(ay, by), dzv = vsub(az, bz);
    vf sx = vadd(ax, bx), sy = vadd(ay, by), sz = vadd(az, bz);
    vf u2 = vfma(dzv, dzv, vfma(dy, dy, vmul(dx, dx)));
    vf v2 = vfma(sz, sz, vfma(sy, sy, vmul(sx, sx)));
    vf y = vsqrt(u2), x = vsqrt(v2), zero = vset1(0.0f);
    vm some = vor(vlt(zero, y), vlt(zero, x));
    vf theta = vsel(some, vmul(vset1(2.0f), vatan2_pos(y, x)), zero);
    vf dl0 = vdot3(ax, ay, az, lt->l), dl1 = vdot3(ax, ay, az, lt->h);
    vf dr0 = vdot3(bx, by, bz, lt->l), dr1 = vdot3(bx, by, bz, lt->h);
    vm lerp = vlt(theta, vset1(SB_LERP_THETA_SPAN_F32));
    vf sum = vadd(v2, u2);
    vf cth = vsel(lerp, vset1(1.0f), vdiv(vsub(v2, u2), sum));               /* cos(2h), tan h = y/x */
    vf inv_sth = vsel(lerp, zero, vdiv(sum, vmul(vset1(2.0f), vmul(x, y)))); /* 1/sin(2h) */
    vf Q0 = vsel(lerp, vsub(dr0, dl0), vmul(vfnma(cth, dl0, dr0), inv_sth));
    vf Q1 = vsel(lerp, vsub(dr1, dl1), vmul(vfnma(cth, dl1, dr1), inv_sth));
    vf w = vmul(theta, vload(iw));
    vf c0, sn0, c1, s1, c2, s2, c4, s4, c64, s64;
    vsincos(vmul(theta, vload(s0)), &sn0, &c0);
    vsincos(w, &s1, &c1);
    /* 2w and 4w by the double-angle formulas: sin keeps its relative precision (kappa
     * below is 4 sin^2(4w)), and 1 - 2 sin^2 has no cancellation. */
    s2 = vmul(vset1(2.0f), vmul(s1, c1));
    c2 = vfnma(vset1(2.0f), vmul(s1, s1), vset1(1.0f));
    s4 = vmul(vset1(2.0f), vmul(s2, c2));
    c4 = vfnma(vset1(2.0f), vmul(s2, s2), vset1(1.0f));
    vsincos(vmul(vset1(64.0f), w), &s64, &c64);
    vf *C = bt.C, *S = bt.S;
    C[0] = c0;
    S[0] = sn0;
    vcmul(c0, sn0, c1, s1, &C[1], &S[1]);
    vcmul(c0, sn0, c2, s2, &C[2], &S[2]);
    vcmul(C[1], S[1], c2, s2, &C[3], &S[3]);
    for (int j = 0; j < 4; ++j) vcmul(C[j], S[j], c4, s4, &C[4 + j], &S[4 + j]);
    vtranspose8(C);
    vtranspose8(S);
    float *f_theta = bt.theta, *f_cth = bt.cth, *f_isth = bt.isth, *f_c64 = bt.c64, *f_s64 = bt.s64;
    float *f_P0 = bt.P0, *f_P1 = bt.P1, *f_Q0 = bt.Q0, *f_Q1 = bt.Q1;
    float *f_kap = bt.kap, *f_eh = bt.eh, *f_s8 = bt.s8;
    vstore(f_theta, theta);
    vstore(f_P0, dl0);
    vstore(f_P1, dl1);
    vstore(f_Q0, Q0);
    vstore(f_Q1, Q1);
    vstore(f_cth, cth);
    vstore(f_isth, inv_sth);
    vf s4s4 = vmul(s4, s4);
    vstore(f_kap, vmul(vset1(4.0f), s4s4)); /* 4 sin^2(4w) = 2 - 2 cos(8w), kept precise */
    vstore(f_eh, vmul(vset1(2.0f), s4s4));  /* 1 - cos(8w) */
    vstore(f_s8, vmul(vset1(2.0f), vmul(s4, c4)));
    vstore(f_c64, c64);
    vstore(f_s64, s64);
    int kd = lt->use_kd, ks = lt->use_ks;
    int (*short_fn)(const sb_light_f *, const sb_ea_row *, const ea_batch *, int, int) =
        kd ? (ks ? ea_short_11 : ea_short_10) : (ks ? ea_short_01 : ea_short_00);
    /* The rows in their order (rows of several triangles may share an image row, and the
     * depth test resolves ties by that order): runs of the timed path in its tight loop,
     * and between them a row of the general path (skip mask or normals, beyond
     * pi - 1e-3). */
    for (int r = short_fn(lt, rows, &bt, 0, count); r < count; r = short_fn(lt, rows, &bt, r + 1, count))
        ea_rest(lt, rows, &bt, r);
}
