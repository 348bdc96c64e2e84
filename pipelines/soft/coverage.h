/* pipelines/soft/coverage.h: exact scanline coverage (SPEC §1), for raster.c.
 *
 * Positions are integers in 1/256 px, and each row's first and last pixel come from an
 * integer division kept incrementally (a Bresenham-style quotient and remainder), so a
 * pixel centre on an edge follows the top-left rule bit for bit. Left edges are
 * inclusive, right edges exclusive, rows y0 <= yc < y2. */
#ifndef SB_COVERAGE_H
#define SB_COVERAGE_H

#include <stdint.h>

#include "soft_internal.h"

static inline int64_t floor_div(int64_t n, int64_t d, int64_t *rem) { /* d > 0 */
    int64_t q = n / d, r = n % d;
    if (r < 0) {
        r += d;
        --q;
    }
    *rem = r;
    return q;
}

static inline int64_t ceil_div(int64_t n, int64_t d) { /* d > 0 */
    int64_t r;
    int64_t q = floor_div(n, d, &r);
    return q + (r > 0);
}

/* The x-crossing of edge a->b (ya < yb) with the row of pixel centres yc = j + 1/2,
 * as the first pixel index whose centre is at or right of it: ceil(N / M) with
 * N = Xa D + (Xb - Xa)(Yc - Ya) - 128 D, M = 256 D, D = Yb - Ya (see the file comment). */
typedef struct edge_x {
    int64_t q, r, m, qs, rs;
} edge_x;

static inline void edge_x_init(edge_x *e, const sb_wvert *a, const sb_wvert *b, int j) {
    int64_t d = (int64_t)b->Y - a->Y, yc = 256 * (int64_t)j + 128;
    int64_t n = (int64_t)a->X * d + ((int64_t)b->X - a->X) * (yc - a->Y) - 128 * d;
    e->m = 256 * d;
    e->q = floor_div(n, e->m, &e->r);
    e->qs = floor_div(256 * ((int64_t)b->X - a->X), e->m, &e->rs);
}

static inline int64_t edge_x_ceil(const edge_x *e) { return e->q + (e->r > 0); }

/* Branch-free: the carry is taken on about a fraction rs/m of the rows, in no pattern the
 * branch predictor could learn, and the walk runs for every row of every triangle. */
static inline void edge_x_step(edge_x *e) {
    e->r += e->rs;
    int64_t carry = -(int64_t)(e->r >= e->m); /* all ones or zero */
    e->r -= e->m & carry;
    e->q += e->qs - carry;
}

#endif
