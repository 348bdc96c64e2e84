/* The EA edge recurrence (see ea_edge.h): setup, direct evaluation, anchors. */
#include <math.h>

#include "coverage.h"
#include "ea_edge.h"

void sb_ea_edge_init(ea_edge *ed, const sb_wvert *a, const sb_wvert *b) {
    ed->na = a->nd;
    ed->nb = b->nd;
    ed->va = (sb_v4d){a->nd[0], a->nd[1], a->nd[2], 0.0};
    ed->vb = (sb_v4d){b->nd[0], b->nd[1], b->nd[2], 0.0};
    sb_slerp_prepare(a->nd, b->nd, &ed->sl);
    ed->ya = a->Y / 256.0;
    ed->inv_dy = 256.0 / ((double)b->Y - a->Y);
    ed->xa = a->X / 256.0;
    ed->slope = ((double)b->X - a->X) / ((double)b->Y - a->Y);
    ed->j_top = (int)ceil_div((int64_t)a->Y - 128, 256);
    ed->j = INT_MIN;
    double w = ed->sl.mode == SB_SLERP_SIN ? ed->sl.theta * ed->inv_dy : 0.0;
    double s = sin(0.5 * w);
    ed->cot = ed->sl.mode == SB_SLERP_SIN ? cos(ed->sl.theta) * ed->sl.inv_sin : 0.0;
    ed->sw = sin(w);
    ed->hk = 2.0 * s * s;
    double k = 4.0 * s * s;
    ed->k = (sb_v4d){k, k, k, k};
    ed->next_anchor = INT_MIN;
    ed->anchor_j = INT_MIN;
}

void sb_ea_edge_eval(const ea_edge *ed, int j, double out[3]) {
    sb_slerp_eval(&ed->sl, ed->na, ed->nb, ((j + 0.5) - ed->ya) * ed->inv_dy, out);
}

/* The state at row j: n(j) = wa na + wb nb and e = n(j+1) - n(j), from one angle B = t theta:
 * wb = sin B / sin theta, wa = sin(theta - B) / sin theta = cos B - cot theta sin B, and the
 * differences to B + w without cancellation (1 - cos w = hk):
 *   d wb = (cos B sin w - sin B hk) / sin theta,  d wa = -wa hk - (cot theta cos B + sin B) sin w. */
static void ea_edge_anchor(ea_edge *ed, int j) {
    ed->j = j;
    ed->next_anchor = j + SB_EA_EDGE_ANCHOR;
    if (ed->anchor_j == j) { /* made before (the other triangle of a shared edge): kept */
        ed->n = ed->an;
        ed->e = ed->ae;
        return;
    }
    if (ed->sl.mode == SB_SLERP_SIN) {
        double t = ((j + 0.5) - ed->ya) * ed->inv_dy, B = t * ed->sl.theta;
        double sB = sin(B), cB = cos(B);
        double wb = sB * ed->sl.inv_sin, wa = cB - ed->cot * sB;
        double db = (cB * ed->sw - sB * ed->hk) * ed->sl.inv_sin;
        double da = -wa * ed->hk - (ed->cot * cB + sB) * ed->sw;
        /* n = wa na + wb nb, e = da na + db nb per channel, in registers: built from
         * scalar stores, the vectors were read back before the stores could forward */
        ed->n = ed->an = ed->va * wa + ed->vb * wb;
        ed->e = ed->ae = ed->va * da + ed->vb * db;
    } else {
        double n0[3], n1[3];
        sb_ea_edge_eval(ed, j, n0);
        sb_ea_edge_eval(ed, j + 1, n1);
        ed->n = ed->an = (sb_v4d){n0[0], n0[1], n0[2], 0.0};
        ed->e = ed->ae = (sb_v4d){n1[0] - n0[0], n1[1] - n0[1], n1[2] - n0[2], 0.0};
    }
    ed->anchor_j = j;
}

void sb_ea_edge_seek_far(ea_edge *ed, int j, sb_v4f *out) {
    if (ed->sl.mode == SB_SLERP_NEAREST) {
        double n[3];
        sb_ea_edge_eval(ed, j, n);
        *out = (sb_v4f){(float)n[0], (float)n[1], (float)n[2], 0.0f};
        return;
    }
    int anchor = ed->j_top + (j - ed->j_top) / SB_EA_EDGE_ANCHOR * SB_EA_EDGE_ANCHOR;
    if (ed->j == INT_MIN || ed->j > j || ed->j < anchor) ea_edge_anchor(ed, anchor);
    while (ed->j < j) ea_edge_step(ed);
    *out = ea_edge_normal_f(ed);
}
