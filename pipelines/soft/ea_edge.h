/* pipelines/soft/ea_edge.h: the EA edge recurrence (SPEC §3), shared by the rasterizer's
 * EA rows (raster.c), ea-direct (ref.c) and the stability probe (ea_probe.c).
 *
 * The normal along an edge, slerp(Na, Nb, t) with t = (yc - ya)/(yb - ya), is a
 * sinusoid in the row index with a fixed angle step w per row, so each component
 * follows the Chebyshev recurrence n[j+1] = 2 cos(w) n[j] - n[j-1] (Barrera, Hast
 * and Bengtsson 2004). That form is unstable for small w (2 cos w rounds to 2 and the
 * step is lost), so it runs in Reinsch's difference form
 *   n[j+1] = n[j] + e[j],  e[j+1] = e[j] - k n[j+1],  k = 4 sin^2(w/2),
 * whose coefficient keeps its relative precision, and restarts from a direct
 * evaluation every SB_EA_EDGE_ANCHOR rows, counted from the edge's top row, so the
 * drift stays bounded on any edge length. The state is double: the step runs once per
 * row, so it costs nothing measurable, while in float32 n += e rounded the same way on
 * every row when e was a few ulps of n (nearly equal normals), a drift of up to half an
 * ulp per row that a steep specular term turned into 2.5e-4 of shade (issue 16). The
 * span kernels get the edge normals rounded to float once. */
#ifndef SB_EA_EDGE_H
#define SB_EA_EDGE_H

#include <limits.h>

#include "soft_internal.h"
#include "span.h"

#define SB_EA_EDGE_ANCHOR 64
typedef double sb_v4d __attribute__((vector_size(32))); /* 3 channels and a zero lane */

typedef struct ea_edge {
    const double *na, *nb;
    sb_v4d va, vb; /* na, nb with a zero lane: the anchor's state in vector operations */
    sb_slerp_d sl;
    double ya, inv_dy;  /* window y of the top vertex, 1 / (yb - ya) */
    double xa, slope;   /* window x of the top vertex, (xb - xa) / (yb - ya) */
    int j_top;          /* first row of the edge; anchors at j_top + m K */
    int j;              /* row of the state below, INT_MIN when none (always for NEAREST) */
    int next_anchor;    /* the first anchor row after j */
    int anchor_j;       /* the row of the saved anchor state below, INT_MIN when none */
    sb_v4d n, e, k;     /* the state: n(j), n(j+1) - n(j); k in every lane */
    sb_v4d an, ae;      /* the state at row anchor_j, as ea_edge_anchor made it */
    double cot, sw, hk; /* cot(theta), sin(w), 1 - cos(w) = 2 sin^2(w/2): ea_edge_anchor */
} ea_edge;


/* Sets up the edge a -> b (a the upper vertex, a->Y < b->Y); no state yet. */
void sb_ea_edge_init(ea_edge *ed, const sb_wvert *a, const sb_wvert *b);
/* The edge normal at row j by direct evaluation in double (SPEC §3). */
void sb_ea_edge_eval(const ea_edge *ed, int j, double out[3]);
/* Moves the edge's state to row j, deterministically: from the anchor at or above j. */
void sb_ea_edge_seek_far(ea_edge *ed, int j, sb_v4f *out);

/* Two double operations per channel. Only files built without -mfma include this header,
 * so the step rounds the same on every build. */
static inline void ea_edge_step(ea_edge *ed) {
    ed->n += ed->e;
    ed->e -= ed->k * ed->n;
    ++ed->j;
}

static inline sb_v4f ea_edge_normal_f(const ea_edge *ed) {
    return __builtin_convertvector(ed->n, sb_v4f); /* each lane rounded once; the fourth stays 0 */
}

/* The edge normal at row j, rounded to float for the span kernel: one step when j is the
 * row after the state's and not an anchor, else sb_ea_edge_seek_far. */
static inline __attribute__((always_inline)) void ea_edge_seek(ea_edge *ed, int j, sb_v4f *out) {
    if (ed->j == j - 1 && j != ed->next_anchor) { /* the next row, not an anchor: one step */
        ea_edge_step(ed);
        *out = ea_edge_normal_f(ed);
        return;
    }
    sb_ea_edge_seek_far(ed, j, out);
}

/* A triangle's three EA edges: the long one V0 -> V2 and the short ones V0 -> V1 and
 * V1 -> V2 (a short edge is set up only when it is not horizontal, and points to a
 * never-read edge otherwise). An edge depends only on its two vertices, so the
 * rasterizer's edge cache (raster.c) shares it between the two triangles that have it. */
typedef struct ea_tri {
    ea_edge *lng, *s01, *s12;
} ea_tri;

#endif
