/* The scanline rasterizer (SPEC §1, §3): a triangle's covered rows (coverage.h), and per
 * row the span set up in double for the interpolant's kernel (span.h) or, for the double
 * references, handed to ref.c.
 *
 * Work is split into blocks of SB_ROW_BLOCK rows that the threads take one at a time
 * (sb_raster_rows). Everything a row computes depends only on the triangle and the row,
 * never on which rows a thread visited before, so the image is bit-identical for every
 * thread count: the EA edge recurrences restart from anchors at fixed rows (ea_edge.h). */
#include <math.h>
#include <string.h>

#include "coverage.h"
#include "gate_slowdown.h"
#include "ea_edge.h"
#include "ref.h"
#include "span.h"
#include "tri.h"

/* ---------------------------------------------------------------- the rows */

/* The span's pixels and depth plane, for every kernel. */
static inline void span_out(const tri_setup *t, int j, int i0, int i1, row_out *o, sb_span_out *so) {
    const sb_wvert *a = t->v[0], *b = t->v[1], *c = t->v[2];
    so->depth = o->depth;
    so->shade = o->shade;
    so->normals = o->normals;
    so->skip = o->skip;
    so->i0 = i0;
    so->i1 = i1;
    so->z0 = (float)lerp3(t, a->z, b->z, c->z, i0 + 0.5, j + 0.5);
    so->dz = t->dz;
    so->bits = t->flags;
}

static void row_bare(const sb_raster_job *job, const tri_setup *t, int j, int i0, int i1, row_out *o) {
    sb_span_out so;
    span_out(t, j, i0, i1, o, &so);
    job->kernels->bare(&so);
}

static void row_gouraud(const sb_raster_job *job, const tri_setup *t, int j, int i0, int i1, row_out *o) {
    const sb_wvert *a = t->v[0], *b = t->v[1], *c = t->v[2];
    sb_span_out so;
    span_out(t, j, i0, i1, o, &so);
    sb_gouraud_span g;
    float n0[3], dn[3];
    double yc = j + 0.5, xs = i0 + 0.5;
    g.s0 = (float)lerp3(t, a->shade, b->shade, c->shade, xs, yc);
    g.ds = t->ds;
    g.n0 = g.dn = NULL;
    if (o->normals) {
        for (int q = 0; q < 3; ++q) {
            n0[q] = (float)lerp3(t, a->nd[q], b->nd[q], c->nd[q], xs, yc);
            dn[q] = (float)(t->b1x * (b->nd[q] - a->nd[q]) + t->b2x * (c->nd[q] - a->nd[q]));
        }
        g.n0 = n0;
        g.dn = dn;
    }
    job->kernels->gouraud(&so, &g);
}

/* Phong's project rule (tri.h) for the kernel, which asks for it where |n|^2 < 1e-12. */
typedef struct phong_row {
    const tri_setup *t;
    double yc;
} phong_row;

static void phong_nearest_cb(const void *ctx, int i, float n[3]) {
    const phong_row *r = ctx;
    const double *nd = phong_nearest(r->t, i + 0.5, r->yc);
    for (int q = 0; q < 3; ++q) n[q] = (float)nd[q];
}

/* What phong's rows of a triangle share: the normal's step per pixel dn (the normal is
 * linear in window x and y), its N.L and N.H steps and |dn|^2, in double. */
typedef struct tri_phong {
    double dn[3], dnl, dnh, cc;
} tri_phong;

static inline __attribute__((always_inline)) void tri_phong_setup(const tri_setup *t, const sb_scene *sc,
                                                                  tri_phong *p) {
    const sb_wvert *a = t->v[0], *b = t->v[1], *c = t->v[2];
    p->dnl = p->dnh = p->cc = 0.0;
    for (int q = 0; q < 3; ++q) {
        p->dn[q] = t->b1x * (b->nd[q] - a->nd[q]) + t->b2x * (c->nd[q] - a->nd[q]);
        p->dnl += p->dn[q] * sc->light_eye[q];
        p->dnh += p->dn[q] * sc->half_eye[q];
        p->cc += p->dn[q] * p->dn[q];
    }
}

/* phong's packed path (issue 15; sb_phong_tri in span.h): the triangle's channels (n's three,
 * N.L, N.H) as values at the centre of the origin pixel (the centroid's) and steps per
 * pixel, in double, rounded once. The path is taken for triangles at most
 * SB_PHONG_PACK_MAX_W pixels wide, whose spans leave lanes idle in the span kernel (a wider
 * one's spans fill them, and the span kernel's vector writes beat the packed lanes' one by
 * one), and only where it is as precise as the span path: where the normal stays long, |n| >= 1/2 on the triangle (every vertex normal within
 * 60 degrees of their normalized sum u: n.u, a convex combination of the vertices' n_i.u,
 * is then >= 1/2, so the project rule and the near-opposite mark never apply), and where
 * no channel's offsets from the origin exceed 1 over the triangle's bounding box (so each
 * lane's two multiply-adds round at most a few 1e-8, as the span path's do; a sliver whose
 * steps are large across it takes the span path). width256 is the triangle's width in 1/256
 * px. Returns 0 where it does not hold. */
#define SB_PHONG_PACK_MAX_W 16
static int tri_phong_pack(const tri_setup *t, int64_t width256, const sb_scene *sc, sb_phong_tri *p) {
    const sb_wvert *const *v = t->v;
    if (width256 > 256 * SB_PHONG_PACK_MAX_W) return 0;
    double u[3], len = 0.0;
    for (int q = 0; q < 3; ++q) {
        u[q] = v[0]->nd[q] + v[1]->nd[q] + v[2]->nd[q];
        len += u[q] * u[q];
    }
    len = sqrt(len);
    if (!(len > 0.0)) return 0;
    for (int k = 0; k < 3; ++k)
        if (!(v[k]->nd[0] * u[0] + v[k]->nd[1] * u[1] + v[k]->nd[2] * u[2] >= 0.5 * len)) return 0;
    p->ox = (int)floor((v[0]->X + v[1]->X + v[2]->X) / 768.0); /* the centroid's pixel */
    p->oy = (int)floor((v[0]->Y + v[1]->Y + v[2]->Y) / 768.0);
    double cx = p->ox + 0.5, cy = p->oy + 0.5, ax = 0.0, ay = 0.0;
    for (int k = 0; k < 3; ++k) {
        double ex = fabs(v[k]->X / 256.0 - cx) + 1.0, ey = fabs(v[k]->Y / 256.0 - cy) + 1.0;
        if (ex > ax) ax = ex;
        if (ey > ay) ay = ey;
    }
    for (int c = 0; c < 5; ++c) {
        double a[3];
        for (int k = 0; k < 3; ++k) {
            const double *n = v[k]->nd;
            a[k] = c < 3    ? n[c]
                   : c == 3 ? n[0] * sc->light_eye[0] + n[1] * sc->light_eye[1] + n[2] * sc->light_eye[2]
                            : n[0] * sc->half_eye[0] + n[1] * sc->half_eye[1] + n[2] * sc->half_eye[2];
        }
        double fx = t->b1x * (a[1] - a[0]) + t->b2x * (a[2] - a[0]);
        double fy = t->b1y * (a[1] - a[0]) + t->b2y * (a[2] - a[0]);
        if (!(fabs(fx) * ax + fabs(fy) * ay <= 1.0)) return 0;
        p->f[c][0] = (float)lerp3(t, a[0], a[1], a[2], cx, cy);
        p->f[c][1] = (float)fx;
        p->f[c][2] = (float)fy;
    }
    p->dz = t->dz;
    p->bits = t->flags;
    return 1;
}

/* The row's linear normal n(k) = n0 + k dn in double, reduced to what the kernel steps:
 * N.L and N.H of n (linear in k) and |n|^2 centred at its minimum (sb_phong_span). */
static void row_phong(const sb_raster_job *job, const tri_setup *t, const tri_phong *tph, int j, int i0, int i1,
                      row_out *o) {
    const sb_wvert *a = t->v[0], *b = t->v[1], *c = t->v[2];
    const sb_scene *sc = job->scene;
    sb_span_out so;
    span_out(t, j, i0, i1, o, &so);
    double yc = j + 0.5, xs = i0 + 0.5, n0[3];
    const double *dn = tph->dn;
    for (int q = 0; q < 3; ++q) n0[q] = lerp3(t, a->nd[q], b->nd[q], c->nd[q], xs, yc);
    sb_phong_span ps;
    double nl0 = 0, dnl = tph->dnl, nh0 = 0, dnh = tph->dnh, cc = tph->cc, nd = 0;
    for (int q = 0; q < 3; ++q) {
        nl0 += n0[q] * sc->light_eye[q];
        nh0 += n0[q] * sc->half_eye[q];
        nd += n0[q] * dn[q];
    }
    /* |n(k)|^2 = |n0|^2 + 2 nd k + cc k^2, written about kc, the point of the span
     * [0, n-1] nearest its minimum -nd/cc: m + 2 g (k - kc) + cc (k - kc)^2 with
     * m = |n(kc)|^2 and g = n(kc).dn. Where the minimum lies inside the span g = 0;
     * where it lies beyond an end, g and k - kc have the same sign on the whole span.
     * Either way all three terms are >= 0 on every pixel of the span, so nothing
     * cancels, and kc stays within the span so that k - K is exact in float. (Centring
     * at the minimum itself, wherever it lay, broke both: with nearly equal normals cc
     * -> 0 and the minimum runs off to +-1e16, issue 16.) */
    double kc = cc > 0.0 ? -nd / cc : 0.0, last = (double)(i1 - i0 - 1), g = 0.0;
    if (!(kc > 0.0)) kc = 0.0; /* also NaN */
    if (kc > last) kc = last;
    if (kc == 0.0 || kc == last) g = nd + cc * kc;
    double K = nearbyint(kc), m = 0.0;
    for (int q = 0; q < 3; ++q) {
        double v = n0[q] + kc * dn[q];
        m += v * v;
    }
    /* N.L and N.H about kc too: near a short normal they are small, and stepped from
     * pixel i0 they would be the difference of two large floats. */
    ps.nlc = (float)(nl0 + kc * dnl);
    ps.dnl = (float)dnl;
    ps.nhc = (float)(nh0 + kc * dnh);
    ps.dnh = (float)dnh;
    ps.m = (float)m;
    ps.c = (float)cc;
    ps.K = (float)K;
    ps.f = (float)(kc - K);
    ps.g2 = (float)(2.0 * g);
    for (int q = 0; q < 3; ++q) {
        ps.nc[q] = (float)(n0[q] + kc * dn[q]);
        ps.dn[q] = (float)dn[q];
    }
    phong_row pr = {t, yc};
    ps.nearest = phong_nearest_cb;
    ps.nearest_ctx = &pr;
    job->kernels->phong(&job->light, &so, &ps);
}

/* taylor's and quadratic's row (issue 13): each channel's polynomial cut along row j, a
 * quadratic in the pixel index k = i - i0 about the span's middle pixel K (sb_poly_span):
 * c = p there, b = dp/dx there, a = T5, in double (times kd for taylor's N.L), then rounded
 * once. */
static inline void poly_ch(const sb_poly2 *p, double scale, double xk, double yc, sb_poly_ch *ch) {
    double u = xk - p->xo, v = yc - p->yo;
    ch->c = (float)(scale * sb_poly2_eval(p, xk, yc));
    ch->b = (float)(scale * (2.0 * p->t[5] * u + p->t[4] * v + p->t[2]));
    ch->a = (float)(scale * p->t[5]);
}

static inline void row_poly(const sb_raster_job *job, const tri_setup *t, const tri_poly *tp, int j, int i0, int i1,
                            row_out *o, sb_span_out *so, sb_poly_span *ps, float n0[3], float dn[3]) {
    span_out(t, j, i0, i1, o, so);
    double yc = j + 0.5;
    ps->K = (i1 - i0 - 1) / 2;
    double xk = i0 + ps->K + 0.5;
    if (job->interp == SB_INTERP_QUADRATIC) {
        poly_ch(&tp->p[0], 1.0, xk, yc, &ps->ch[0]);
    } else {
        if (job->light.use_kd) poly_ch(&tp->p[0], job->scene->material.kd, xk, yc, &ps->ch[0]);
        if (job->light.use_ks) poly_ch(&tp->p[1], 1.0, xk, yc, &ps->ch[1]);
    }
    ps->n0 = ps->dn = NULL;
    if (o->normals) { /* the normalized linear interpolation, as gouraud's (SPEC §5) */
        const sb_wvert *a = t->v[0], *b = t->v[1], *c = t->v[2];
        for (int q = 0; q < 3; ++q) {
            n0[q] = (float)lerp3(t, a->nd[q], b->nd[q], c->nd[q], i0 + 0.5, yc);
            dn[q] = (float)(t->b1x * (b->nd[q] - a->nd[q]) + t->b2x * (c->nd[q] - a->nd[q]));
        }
        ps->n0 = n0;
        ps->dn = dn;
    }
}

static void row_taylor(const sb_raster_job *job, const tri_setup *t, const tri_poly *tp, int j, int i0, int i1,
                       row_out *o) {
    sb_span_out so;
    sb_poly_span ps;
    float n0[3], dn[3];
    row_poly(job, t, tp, j, i0, i1, o, &so, &ps, n0, dn);
    job->kernels->taylor(&job->light, &so, &ps);
}

static void row_quadratic(const sb_raster_job *job, const tri_setup *t, const tri_poly *tp, int j, int i0, int i1,
                          row_out *o) {
    sb_span_out so;
    sb_poly_span ps;
    float n0[3], dn[3];
    row_poly(job, t, tp, j, i0, i1, o, &so, &ps, n0, dn);
    job->kernels->quadratic(&so, &ps);
}

/* A thread's EA edges of recently drawn triangles, by their two vertices (direct-mapped
 * by the vertex pair; a miss just sets the edge up again). An edge's setup and recurrence
 * state depend only on its two vertices, so the two triangles that share an edge share
 * its entry, and a triangle's edges carry over from one of its blocks to the next. The
 * state a row reads does not depend on where the recurrence stood before (ea_edge_seek),
 * so neither do the values. */
#define SB_EA_CACHE 2048
typedef struct ea_cache_entry {
    uint32_t a, b, frame; /* the vertices' indices; frame 0: empty (frame_no starts at 1) */
    ea_edge ed;
} ea_cache_entry;

size_t sb_raster_ea_cache_bytes(void) { return SB_EA_CACHE * sizeof(ea_cache_entry); }

/* Queues the row's EA span (SPEC §3: the edge points and normals, left and right); the
 * kernel runs up to SB_EA_BATCH of them at once. se is the row's short edge. */
static inline __attribute__((always_inline)) void row_ea(const tri_setup *t, ea_tri *et, ea_edge *se, int j, int i0,
                                                         int i1, row_out *o, sb_ea_row *batch) {
    span_out(t, j, i0, i1, o, &batch->o);
    double yc = j + 0.5;
    sb_v4f nlong, nshort;
    ea_edge_seek(et->lng, j, &nlong);
    ea_edge_seek(se, j, &nshort);
    double xlong = et->lng->xa + et->lng->slope * (yc - et->lng->ya);
    double xshort = se->xa + se->slope * (yc - se->ya);
    /* The point with the smaller x is the left one. */
    int short_left = xshort < xlong;
    batch->xl = short_left ? xshort : xlong;
    batch->xr = short_left ? xlong : xshort;
    sb_v4f nl = short_left ? nshort : nlong, nr = short_left ? nlong : nshort;
    memcpy(batch->a, &nl, sizeof batch->a);
    memcpy(batch->b, &nr, sizeof batch->b);
    if (et->lng->sl.skip | se->sl.skip) batch->o.bits |= SB_SKIP_NEAR_OPPOSITE;
}

/* ------------------------------------------------------------ the triangle */

/* The triangle's barycentric planes in window units, from its snapped vertices sorted by
 * y (SPEC §1: everything after snapping comes from the snapped positions). */
static inline __attribute__((always_inline)) void tri_planes(tri_setup *t, const sb_wvert *const v[3], uint32_t flags) {
    memcpy(t->v, v, sizeof t->v);
    t->flags = (uint8_t)flags;
    t->x0 = v[0]->X / 256.0;
    t->y0 = v[0]->Y / 256.0;
    double x1 = v[1]->X / 256.0 - t->x0, y1 = v[1]->Y / 256.0 - t->y0;
    double x2 = v[2]->X / 256.0 - t->x0, y2 = v[2]->Y / 256.0 - t->y0;
    double det = x1 * y2 - x2 * y1; /* nonzero: zero-area triangles were dropped */
    t->b1x = y2 / det;
    t->b1y = -x2 / det;
    t->b2x = -y1 / det;
    t->b2y = x1 / det;
    t->dz = (float)(t->b1x * (v[1]->z - v[0]->z) + t->b2x * (v[2]->z - v[0]->z));
    t->ds = (float)(t->b1x * (v[1]->shade - v[0]->shade) + t->b2x * (v[2]->shade - v[0]->shade));
}

/* The EA edge a -> b: from the thread's cache when this frame set it up already (for
 * this triangle in an earlier block, or for the neighbour that shares it), else set up
 * in its cache entry, or in *local without a cache or when the entry holds another edge
 * of this triangle. taken[] holds the triangle's entries; the edge's goes to taken[k]. */
static inline __attribute__((always_inline)) ea_edge *tri_ea_edge(const sb_raster_job *job, const sb_wvert *a,
                                                                  const sb_wvert *b, ea_cache_entry *cache,
                                                                  ea_cache_entry *taken[3], int k, ea_edge *local) {
    if (cache) {
        uint32_t ia = (uint32_t)(a - job->verts), ib = (uint32_t)(b - job->verts);
        ea_cache_entry *ce = &cache[((ia * 0x9E3779B1u) ^ (ib * 0x85EBCA77u)) >> 20 & (SB_EA_CACHE - 1)];
        int hit = ce->a == ia && ce->b == ib && ce->frame == job->frame_no;
        if (hit || (ce != taken[0] && ce != taken[1])) {
            taken[k] = ce; /* this triangle's now, hit or not: its other edges must not evict it */
            if (!hit) {
                ce->a = ia;
                ce->b = ib;
                ce->frame = job->frame_no;
                sb_ea_edge_init(&ce->ed, a, b);
            }
            return &ce->ed;
        }
    }
    sb_ea_edge_init(local, a, b);
    return local;
}

/* The triangle's EA edges (ea_tri); local holds those the cache cannot. */
static inline __attribute__((always_inline)) void tri_ea_edges(const sb_raster_job *job, const sb_wvert *const v[3],
                                                               ea_cache_entry *cache, ea_tri *et, ea_edge local[3]) {
    ea_cache_entry *taken[3] = {NULL, NULL, NULL};
    et->lng = tri_ea_edge(job, v[0], v[2], cache, taken, 0, &local[0]);
    et->s01 = et->s12 = &local[1]; /* never read when horizontal */
    if (v[1]->Y > v[0]->Y) et->s01 = tri_ea_edge(job, v[0], v[1], cache, taken, 1, &local[1]);
    if (v[2]->Y > v[1]->Y) et->s12 = tri_ea_edge(job, v[1], v[2], cache, taken, 2, &local[2]);
}

/* One covered span [i0, i1) of row j (its pixels in o) to its interpolant: set up and drawn, or for ea
 * queued in the batch (drawn SB_EA_BATCH at a time). jm is V1's row. */
static inline __attribute__((always_inline)) void tri_span(const sb_raster_job *job, const tri_setup *t, ea_tri *et,
                                                           const tri_poly *tp, const tri_phong *tph, int j, int jm,
                                                           int i0, int i1, row_out *o, sb_ea_row *batch, int *nbatch) {
    if (job->flags & SB_SOFT_BARE) {
        row_bare(job, t, j, i0, i1, o);
        return;
    }
    SB_GATE_SLOW(SOFT_ALL, (i1 - i0 + 7) / 8);
    switch (job->interp) {
    case SB_INTERP_GOURAUD: row_gouraud(job, t, j, i0, i1, o); break;
    case SB_INTERP_PHONG: row_phong(job, t, tph, j, i0, i1, o); break;
    case SB_INTERP_PHONG_F64: sb_row_phong_f64(job, t, j, i0, i1, o); break;
    case SB_INTERP_GOURAUD_F64: sb_row_gouraud_f64(job, t, j, i0, i1, o); break;
    case SB_INTERP_EA:
        row_ea(t, et, j < jm ? et->s01 : et->s12, j, i0, i1, o, &batch[*nbatch]);
        if (++*nbatch == SB_EA_BATCH) {
            job->kernels->ea(&job->light, batch, *nbatch);
            *nbatch = 0;
        }
        break;
    case SB_INTERP_EA_DIRECT: sb_row_ea_direct(job, t, et, j, i0, i1, o); break;
    case SB_INTERP_TAYLOR: row_taylor(job, t, tp, j, i0, i1, o); break;
    case SB_INTERP_QUADRATIC: row_quadratic(job, t, tp, j, i0, i1, o); break;
    case SB_INTERP_TAYLOR_F64:
    case SB_INTERP_QUADRATIC_F64: sb_row_poly_f64(job, t, tp, j, i0, i1, o); break;
    default: break;
    }
}

/* A thread's EA spans not yet drawn: up to SB_EA_BATCH rows, of one triangle or of
 * several, in the order they were queued (the kernel draws them in that order, so a later
 * triangle's pixel still loses a depth tie to an earlier one's). Each row carries its own
 * edge data, and its values do not depend on the batch it is in (span_ea.h). A triangle
 * of a 256² bunny has one or two spans, so batching by triangle left the batch setup's
 * lanes mostly idle. */
typedef struct ea_queue {
    sb_ea_row rows[SB_EA_BATCH];
    int n;
} ea_queue;

/* Draws the triangle on rows [row_begin, row_end) (one row block); its EA spans are
 * queued in q. */
static void raster_triangle(const sb_raster_job *job, uint32_t ti, int row_begin, int row_end, ea_cache_entry *cache,
                            ea_queue *q, sb_thread_stats *stats) {
    const sb_tri *tri = &job->tris[ti];
    const sb_wvert *v[3] = {&job->verts[tri->v[0]], &job->verts[tri->v[1]], &job->verts[tri->v[2]]};
    /* Sort by y, top first (ties keep their order; SPEC §3 does not depend on it). */
    if (v[1]->Y < v[0]->Y) {
        const sb_wvert *s = v[0];
        v[0] = v[1];
        v[1] = s;
    }
    if (v[2]->Y < v[1]->Y) {
        const sb_wvert *s = v[1];
        v[1] = v[2];
        v[2] = s;
    }
    if (v[1]->Y < v[0]->Y) {
        const sb_wvert *s = v[0];
        v[0] = v[1];
        v[1] = s;
    }
    int64_t jb = ceil_div((int64_t)v[0]->Y - 128, 256), je = ceil_div((int64_t)v[2]->Y - 128, 256);
    if (jb < row_begin) jb = row_begin;
    if (je > row_end) je = row_end;
    if (jb >= je) return;
    int W = job->width;
    /* The block's covered spans first: coverage needs only the snapped vertices, and at
     * low resolution about half the triangles of a real mesh cover no pixel centre (the
     * bunny at 256²), so nothing else is set up for those. The columns first: no pixel
     * centre i + 1/2 in [x_min, x_max) means no span (as tri_rows in bucket.c for rows). */
    int32_t xlo = v[0]->X, xhi = v[0]->X;
    for (int k = 1; k < 3; ++k) {
        if (v[k]->X < xlo) xlo = v[k]->X;
        if (v[k]->X > xhi) xhi = v[k]->X;
    }
    int64_t c0 = sb_centre_ceil(xlo), c1 = sb_centre_ceil(xhi);
    if (c0 < 0) c0 = 0;
    if (c1 > W) c1 = W;
    if (c0 >= c1) return;
    int jm = (int)ceil_div((int64_t)v[1]->Y - 128, 256); /* rows below use V1->V2 */
    int right_short = sb_area2(v[0], v[1], v[2]) > 0;    /* V1 right of the long edge */
    sb_phong_row rows[SB_ROW_BLOCK];                     /* the spans j, [i0, i1); z0 is the packed path's */
    int nrows = 0;
    edge_x el, er;
    int j = (int)jb, block_end = (int)je;
    /* Within a block, walk the two edges incrementally; re-init at V1's row. */
    int seg_end = (j < jm && jm < block_end) ? jm : block_end;
    for (;;) {
        const sb_wvert *sa = j < jm ? v[0] : v[1], *sb = j < jm ? v[1] : v[2];
        const sb_wvert *la = right_short ? v[0] : sa, *lb = right_short ? v[2] : sb;
        const sb_wvert *ra = right_short ? sa : v[0], *rb = right_short ? sb : v[2];
        edge_x_init(&el, la, lb, j);
        edge_x_init(&er, ra, rb, j);
        for (; j < seg_end; ++j) {
            int64_t i0 = edge_x_ceil(&el), i1 = edge_x_ceil(&er);
            edge_x_step(&el);
            edge_x_step(&er);
            if (i0 < 0) i0 = 0;
            if (i1 > W) i1 = W;
            if (i0 >= i1) continue;
            rows[nrows].j = j;
            rows[nrows].i0 = (int)i0;
            rows[nrows++].i1 = (int)i1;
        }
        if (j >= block_end) break;
        seg_end = block_end;
    }
    if (!nrows) return;
    tri_setup t;
    tri_planes(&t, v, tri->flags);
    ea_tri et = {NULL, NULL, NULL};
    ea_edge et_local[3];
    if (job->interp == SB_INTERP_EA || job->interp == SB_INTERP_EA_DIRECT) tri_ea_edges(job, v, cache, &et, et_local);
    tri_poly tp;
    if (is_poly_interp(job->interp)) tri_poly_setup(&t, job->scene, job->interp, &tp);
    tri_phong tph = {{0.0, 0.0, 0.0}, 0.0, 0.0, 0.0};
    sb_phong_tri pack;
    int packed = 0;
    if (job->interp == SB_INTERP_PHONG && !(job->flags & SB_SOFT_BARE)) {
        packed = job->phong_pack && tri_phong_pack(&t, (int64_t)xhi - xlo, job->scene, &pack);
        if (!packed) tri_phong_setup(&t, job->scene, &tph);
    }
    for (int r = 0; r < nrows; ++r) {
        int rj = rows[r].j, i0 = rows[r].i0, i1 = rows[r].i1;
        ++stats->spans;
        stats->span_pixels += (size_t)(i1 - i0);
        if (packed) {
            SB_GATE_SLOW(SOFT_ALL, (i1 - i0 + 7) / 8);
            rows[r].z0 = (float)lerp3(&t, v[0]->z, v[1]->z, v[2]->z, i0 + 0.5, rj + 0.5); /* as span_out */
            continue;
        }
        size_t row = (size_t)rj * W;
        row_out o = {job->shade + row, job->depth + row, job->normals ? job->normals + 3 * row : NULL,
                     job->skip ? job->skip + row : NULL};
        tri_span(job, &t, &et, &tp, &tph, rj, jm, i0, i1, &o, q->rows, &q->n);
    }
    if (packed) {
        pack.width = W;
        pack.depth = job->depth;
        pack.shade = job->shade;
        pack.normals = job->normals;
        pack.skip = job->skip;
        pack.rows = rows;
        pack.nrows = nrows;
        job->kernels->phong_tri(&job->light, &pack);
    }
}

void sb_raster_rows(const sb_raster_job *job, int index, int count) {
    (void)count;
    int W = job->width, H = job->height;
    sb_thread_stats *stats = &job->stats[index];
    stats->spans = stats->span_pixels = 0;
    ea_cache_entry *cache =
        (job->interp == SB_INTERP_EA || job->interp == SB_INTERP_EA_DIRECT) && index < job->ea_cache_count
            ? job->ea_cache[index]
            : NULL;
    ea_queue q;
    q.n = 0;
    for (;;) {
        int k = __atomic_fetch_add(job->next_block, 1, __ATOMIC_RELAXED);
        if (k >= job->block_count) break;
        uint32_t b = job->block_order[k];
        int jb = (int)b * SB_ROW_BLOCK, rows = H - jb < SB_ROW_BLOCK ? H - jb : SB_ROW_BLOCK;
        size_t first = (size_t)jb * W, n = (size_t)rows * W;
        for (size_t i = 0; i < n; ++i) job->depth[first + i] = 1.0f;
        if (job->skip) memset(job->skip + first, 0, n);
        for (uint32_t t = job->bucket_start[b]; t < job->bucket_start[b + 1]; ++t)
            raster_triangle(job, job->bucket_tris[t], jb, jb + rows, cache, &q, stats);
        if (q.n) job->kernels->ea(&job->light, q.rows, q.n); /* the block's last EA spans */
        q.n = 0;
    }
}
