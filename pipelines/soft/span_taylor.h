/* pipelines/soft/span_taylor.h: taylor's span (issue 13; Bishop and Weimer 1986): the
 * second-order Taylor polynomials of N.L/|N| and N.H/|N| (the row's cut, sb_poly_span in
 * span.h; raster.c sets them up in double per row from sb_taylor_poly, the first times kd)
 * stepped by forward differences (span_poly.h), then SPEC §2 on the two values:
 *   ka + max(0, kd pl) + ks min(1, max(0, ph))^shininess   (sb_taylor_shade, ../shading.h).
 * pl is not clamped above: the approximation's overshoot stays visible in the shade.
 * The power is spec_pow's rounded form (span_write.h): vpowi for an integer shininess up
 * to SB_POW_INT_MAX (double products, as phong's), else vpow01r (span_math.h), phong's
 * vectorized power with rounded products. Either way both kernel builds give the same
 * bits (it was one libm powf call per lane, which made taylor 1.13-1.65x phong's time on
 * specular scenes, PERFORMANCE.md). */

static inline __attribute__((always_inline)) void taylor_loop(const sb_light_f *lt, const sb_span_out *o,
                                                              const sb_poly_span *ps, const int kd, const int ks,
                                                              const int slow) {
    int n = o->i1 - o->i0;
    poly_lanes l0 = poly_lanes_of(&ps->ch[0]), l1 = poly_lanes_of(&ps->ch[1]);
    vf zero = vset1(0.0f), one = vset1(1.0f), eight = vset1(8.0f);
    vf ka = vset1(lt->ka), ksv = vset1(lt->ks);
    vf shv = vset1(lt->shininess), x0 = vset1(lt->pow_x0);
    const unsigned pn = lt->pow_n;
    vf z0 = vset1(o->z0), dz = vset1(o->dz), k = viota();
    vf d0 = zero, e0 = zero, d1 = zero, e1 = zero;
    for (int c = 0; c < n;) {
        vf u = poly_u(c, ps->K);
        if (kd) poly_seed(&l0, u, &d0, &e0);
        if (ks) poly_seed(&l1, u, &d1, &e1);
        int end = c + SB_POLY_SPAN_ANCHOR < n ? c + SB_POLY_SPAN_ANCHOR : n;
        for (; c < end; c += 8, k = vadd(k, eight)) {
            vf sh = ka;
            if (kd) sh = vadd(sh, vmax(d0, zero));
            if (ks) sh = vadd(sh, vmulr(ksv, spec_pow(vmin(vmax(d1, zero), one), shv, x0, pn, 0)));
            vf z = vadd(vmulr(k, dz), z0);
            poly_put(o, ps, c, n, slow, k, z, sh);
            if (kd) poly_step(&l0, &d0, &e0);
            if (ks) poly_step(&l1, &d1, &e1);
        }
    }
}

/* Each case calls the loop with constant flags, so that the compiler drops the unused
 * terms from it. k_phong (span_phong.h) dispatches alike on purpose: each interpolant's
 * kernel stays in its own file (STYLE.md 2), and the two loops differ. */
static void k_taylor(const sb_light_f *lt, const sb_span_out *o, const sb_poly_span *ps) {
    if (SB_SLOW(o)) taylor_loop(lt, o, ps, lt->use_kd, lt->use_ks, 1);
    else if (lt->use_kd && !lt->use_ks) taylor_loop(lt, o, ps, 1, 0, 0);
    else if (!lt->use_kd && lt->use_ks) taylor_loop(lt, o, ps, 0, 1, 0);
    else if (lt->use_kd && lt->use_ks) taylor_loop(lt, o, ps, 1, 1, 0);
    else taylor_loop(lt, o, ps, 0, 0, 0);
}
