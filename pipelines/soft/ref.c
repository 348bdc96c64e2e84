/* The double references of SPEC §3, per pixel (deliberately not optimized): phong-f64,
 * gouraud-f64 (issue 12), ea-direct (seed eq. (4) along the edges and the span), and taylor-f64 and
 * quadratic-f64 (the per-triangle polynomials of issue 13, evaluated at each pixel). Baselines the fast kernels are
 * timed against, and oracles for the tests; rows are handed here by raster.c. */
#include <math.h>
#include <string.h>

#include "ea_edge.h"
#include "ref.h"

/* The depth test LESS at pixel i (centre x, yc) in the triangle's depth plane: 1 and the
 * depth in *z where the fragment wins, else 0 (with a near tie marked in the skip mask). */
static int ref_depth_test(const tri_setup *t, row_out *o, int i, double x, double yc, float *z) {
    const sb_wvert *a = t->v[0], *b = t->v[1], *c = t->v[2];
    *z = (float)lerp3(t, a->z, b->z, c->z, x, yc);
    if (*z < o->depth[i]) return 1;
    if (o->skip) mark_lost(o->skip + i, *z, o->depth[i]);
    return 0;
}

/* Writes a winning fragment: skip bits, depth, shade(n) in double (SPEC §2), the normal. */
static void ref_write(const sb_scene *sc, row_out *o, int i, float z, uint8_t bits, const double n[3]) {
    if (o->skip) store_skip(o->skip + i, z, o->depth[i], bits);
    o->depth[i] = z;
    o->shade[i] = (float)sb_shade_ref(sc, n);
    if (o->normals)
        for (int q = 0; q < 3; ++q) o->normals[3 * (size_t)i + q] = (float)n[q];
}

void sb_row_phong_f64(const sb_raster_job *job, const tri_setup *t, int j, int i0, int i1, row_out *o) {
    const sb_wvert *a = t->v[0], *b = t->v[1], *c = t->v[2];
    double yc = j + 0.5;
    for (int i = i0; i < i1; ++i) {
        double x = i + 0.5;
        float z;
        if (!ref_depth_test(t, o, i, x, yc, &z)) continue;
        double nn[3], l2 = 0.0;
        for (int q = 0; q < 3; ++q) {
            nn[q] = lerp3(t, a->nd[q], b->nd[q], c->nd[q], x, yc);
            l2 += nn[q] * nn[q];
        }
        uint8_t bits = t->flags;
        if (l2 < 1e-6) bits |= SB_SKIP_NEAR_OPPOSITE;
        if (l2 < 1e-12) {
            const double *nd = phong_nearest(t, x, yc);
            memcpy(nn, nd, sizeof nn);
            l2 = 1.0;
        }
        double inv = 1.0 / sqrt(l2);
        for (int q = 0; q < 3; ++q) nn[q] *= inv;
        ref_write(job->scene, o, i, z, bits, nn);
    }
}

void sb_row_gouraud_f64(const sb_raster_job *job, const tri_setup *t, int j, int i0, int i1, row_out *o) {
    const sb_wvert *a = t->v[0], *b = t->v[1], *c = t->v[2];
    const sb_scene *sc = job->scene;
    const double sa = sb_shade_ref(sc, a->nd), sb = sb_shade_ref(sc, b->nd), scc = sb_shade_ref(sc, c->nd);
    double yc = j + 0.5;
    for (int i = i0; i < i1; ++i) {
        double x = i + 0.5;
        float z;
        if (!ref_depth_test(t, o, i, x, yc, &z)) continue;
        if (o->skip) store_skip(o->skip + i, z, o->depth[i], t->flags);
        o->depth[i] = z;
        o->shade[i] = (float)lerp3(t, sa, sb, scc, x, yc);
        if (o->normals) {
            double nn[3], l2 = 0.0;
            for (int q = 0; q < 3; ++q) {
                nn[q] = lerp3(t, a->nd[q], b->nd[q], c->nd[q], x, yc);
                l2 += nn[q] * nn[q];
            }
            double inv = l2 > 0 ? 1.0 / sqrt(l2) : 0.0;
            for (int q = 0; q < 3; ++q) o->normals[3 * (size_t)i + q] = (float)(nn[q] * inv);
        }
    }
}

static double edge_x_at(const sb_wvert *a, const sb_wvert *b, double yc) {
    double xa = a->X / 256.0, xb = b->X / 256.0, ya = a->Y / 256.0, yb = b->Y / 256.0;
    return xa + (xb - xa) * ((yc - ya) / (yb - ya));
}

/* ea-direct: seed eq. (4) evaluated per pixel in double, edges and span (SPEC §3). */
void sb_row_ea_direct(const sb_raster_job *job, const tri_setup *t, ea_tri *et, int j, int i0, int i1, row_out *o) {
    double yc = j + 0.5;
    int upper = 256 * (int64_t)j + 128 < t->v[1]->Y;
    const sb_wvert *sa = upper ? t->v[0] : t->v[1], *sb = upper ? t->v[1] : t->v[2];
    ea_edge *se = upper ? et->s01 : et->s12;
    double nlong[3], nshort[3];
    sb_ea_edge_eval(et->lng, j, nlong);
    sb_ea_edge_eval(se, j, nshort);
    double xlong = edge_x_at(t->v[0], t->v[2], yc), xshort = edge_x_at(sa, sb, yc);
    int short_left = xshort < xlong;
    double xl = short_left ? xshort : xlong, xr = short_left ? xlong : xshort;
    const double *nl = short_left ? nshort : nlong, *nr = short_left ? nlong : nshort;
    sb_slerp_d sl;
    sb_slerp_prepare(nl, nr, &sl);
    uint8_t bits = (uint8_t)(t->flags | ((et->lng->sl.skip || se->sl.skip || sl.skip) ? SB_SKIP_NEAR_OPPOSITE : 0));
    double inv_w = 1.0 / (xr - xl);
    for (int i = i0; i < i1; ++i) {
        double x = i + 0.5;
        float z;
        if (!ref_depth_test(t, o, i, x, yc, &z)) continue;
        double n[3];
        sb_slerp_eval(&sl, nl, nr, (x - xl) * inv_w, n);
        ref_write(job->scene, o, i, z, bits, n);
    }
}

/* taylor-f64 and quadratic-f64 (issue 13): the definitions evaluated per pixel in double:
 * taylor's polynomials, and quadratic's Lagrange form Q(b) on its six node values (not its
 * monomial form, whose coefficients grow as 1/area on slivers and cancel: 1.8e-5 off on a
 * 7000-px sliver, tests/diff case 863414). */
void sb_row_poly_f64(const sb_raster_job *job, const tri_setup *t, const tri_poly *tp, int j, int i0, int i1,
                     row_out *o) {
    const sb_wvert *a = t->v[0], *b = t->v[1], *c = t->v[2];
    const sb_material *m = &job->scene->material;
    int quadratic = job->interp == SB_INTERP_QUADRATIC_F64;
    double yc = j + 0.5;
    for (int i = i0; i < i1; ++i) {
        double x = i + 0.5;
        float z;
        if (!ref_depth_test(t, o, i, x, yc, &z)) continue;
        double s;
        if (quadratic) {
            const double *S = tp->node;
            double b1 = plane_at(t, t->b1x, t->b1y, x, yc), b2 = plane_at(t, t->b2x, t->b2y, x, yc);
            double b0 = 1.0 - b1 - b2;
            s = S[0] * b0 * (2.0 * b0 - 1.0) + S[1] * b1 * (2.0 * b1 - 1.0) + S[2] * b2 * (2.0 * b2 - 1.0) +
                4.0 * (S[3] * b0 * b1 + S[4] * b1 * b2 + S[5] * b0 * b2);
        } else {
            double pl = m->kd != 0.0 ? sb_poly2_eval(&tp->p[0], x, yc) : 0.0;
            double ph = m->ks != 0.0 ? sb_poly2_eval(&tp->p[1], x, yc) : 0.0;
            s = sb_taylor_shade(m, pl, ph);
        }
        if (o->skip) store_skip(o->skip + i, z, o->depth[i], t->flags);
        o->depth[i] = z;
        o->shade[i] = (float)s;
        if (o->normals) { /* the normalized linear interpolation, as gouraud's (SPEC §5) */
            double n[3], l2 = 0.0;
            for (int q = 0; q < 3; ++q) {
                n[q] = lerp3(t, a->nd[q], b->nd[q], c->nd[q], x, yc);
                l2 += n[q] * n[q];
            }
            double inv = l2 > 1e-300 ? 1.0 / sqrt(l2) : 0.0;
            for (int q = 0; q < 3; ++q) o->normals[3 * (size_t)i + q] = (float)(n[q] * inv);
        }
    }
}
