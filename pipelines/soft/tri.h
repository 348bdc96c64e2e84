/* pipelines/soft/tri.h: a triangle set up for its rows (raster.c), and what the row
 * functions of raster.c and the double references of ref.c share: a row's output, the
 * barycentric planes in double, the depth test's skip bits, Phong's project rule, and
 * taylor's and quadratic's per-triangle polynomials. */
#ifndef SB_TRI_H
#define SB_TRI_H

#include <stdint.h>
#include <string.h>

#include "soft_internal.h"

typedef struct tri_setup {
    const sb_wvert *v[3];      /* sorted by y, top first */
    double x0, y0;             /* V0 in window units */
    double b1x, b1y, b2x, b2y; /* barycentric planes: b_i = b_ix (x - x0) + b_iy (y - y0) */
    float dz, ds;              /* depth and vertex shade per pixel in x, for every row's span */
    uint8_t flags;
} tri_setup;

typedef struct row_out {
    float *shade, *depth, *normals;
    uint8_t *skip;
} row_out;

static inline void store_skip(uint8_t *skip, float z, float old, uint8_t bits) {
    *skip = (uint8_t)(bits | ((old < 1.0f && old - z < SB_DEPTH_TIE) ? SB_SKIP_DEPTH_TIE : 0));
}

static inline void mark_lost(uint8_t *skip, float z, float old) {
    if (z - old < SB_DEPTH_TIE) *skip |= SB_SKIP_DEPTH_TIE;
}

static inline double plane_at(const tri_setup *t, double bx, double by, double x, double y) {
    return bx * (x - t->x0) + by * (y - t->y0);
}

/* The linear interpolation of a vertex attribute at (x, y), in double. */
static inline double lerp3(const tri_setup *t, double a0, double a1, double a2, double x, double y) {
    double b1 = plane_at(t, t->b1x, t->b1y, x, y), b2 = plane_at(t, t->b2x, t->b2y, x, y);
    return a0 + b1 * (a1 - a0) + b2 * (a2 - a0);
}

/* Phong's project rule where the interpolated normal is shorter than 1e-6: the normal
 * of the vertex with the largest barycentric weight (finite, unit; as the shaders do). */
static inline const double *phong_nearest(const tri_setup *t, double x, double y) {
    double b1 = plane_at(t, t->b1x, t->b1y, x, y), b2 = plane_at(t, t->b2x, t->b2y, x, y);
    double b0 = 1.0 - b1 - b2;
    if (b0 >= b1 && b0 >= b2) return t->v[0]->nd;
    return b1 >= b2 ? t->v[1]->nd : t->v[2]->nd;
}

/* taylor's and quadratic's per-triangle polynomials (../shading.h, in double), from the
 * snapped window vertices sorted by y: taylor's of N.L (p[0]) and N.H (p[1]), each only
 * where its lighting term runs; quadratic's of the shade (p[0]). Their project rules set
 * SB_SKIP_NEAR_OPPOSITE on the triangle's pixels (t->flags). */
typedef struct tri_poly {
    sb_poly2 p[2];
    double node[6]; /* quadratic: S0, S1, S2, S01, S12, S02 (quadratic-f64 evaluates Q(b)) */
} tri_poly;

static inline int is_poly_interp(sb_interp interp) {
    return interp == SB_INTERP_TAYLOR || interp == SB_INTERP_QUADRATIC || interp == SB_INTERP_TAYLOR_F64 ||
           interp == SB_INTERP_QUADRATIC_F64;
}

static inline void tri_poly_setup(tri_setup *t, const sb_scene *sc, sb_interp interp, tri_poly *tp) {
    double x[3], y[3];
    const double *n[3];
    for (int k = 0; k < 3; ++k) {
        x[k] = t->v[k]->X / 256.0;
        y[k] = t->v[k]->Y / 256.0;
        n[k] = t->v[k]->nd;
    }
    int rule = 0;
    if (interp == SB_INTERP_QUADRATIC || interp == SB_INTERP_QUADRATIC_F64) {
        rule = sb_quadratic_poly(sc, x, y, n, &tp->p[0]);
        if (interp == SB_INTERP_QUADRATIC_F64) (void)sb_quadratic_nodes(sc, n, tp->node, tp->node + 3);
    } else {
        memset(tp, 0, sizeof *tp);
        if (sc->material.kd != 0.0) rule |= sb_taylor_poly(x, y, n, sc->light_eye, &tp->p[0]);
        if (sc->material.ks != 0.0) rule |= sb_taylor_poly(x, y, n, sc->half_eye, &tp->p[1]);
    }
    if (rule) t->flags |= SB_SKIP_NEAR_OPPOSITE;
}

#endif
