/* The soft path's geometry stage: the seed's transform stages per vertex in double,
 * near-plane and guard-band clipping in clip space (SPEC §1), snapping to 1/256 px, and
 * culling and zero-area removal on the snapped positions, in file order. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "soft_internal.h"
#include "stages.h"

/* Clip planes, as bits of a vertex's outcode. The guard band keeps window positions
 * within +-2^20 px so that 1/256-px integers and their edge products fit in int64. */
enum { OUT_NEAR = 1, OUT_XP = 2, OUT_XN = 4, OUT_YP = 8, OUT_YN = 16 };
#define SB_GUARD_PX 1048576.0 /* 2^20 */

/* A vertex during clipping: clip coordinates (window coordinates with w = 1 for the
 * screen camera) and the unit eye-space normal. */
typedef struct cvert {
    double p[4];
    double n[3];
} cvert;

typedef struct frame_geo {
    const sb_scene *scene;
    int width, height;
    int screen;
    int vertex_shades; /* gouraud: shade each vertex; the others never read it */
    double gx, gy;     /* guard band in NDC units */
} frame_geo;

static double plane_dist(const frame_geo *g, int plane, const double p[4]) {
    if (g->screen) {
        switch (plane) {
        case OUT_NEAR: return p[2]; /* window depth >= 0 */
        case OUT_XP: return SB_GUARD_PX - p[0];
        case OUT_XN: return SB_GUARD_PX + p[0];
        case OUT_YP: return SB_GUARD_PX - p[1];
        default: return SB_GUARD_PX + p[1];
        }
    }
    switch (plane) {
    case OUT_NEAR: return p[2] + p[3]; /* z_clip >= -w (SPEC §1) */
    case OUT_XP: return g->gx * p[3] - p[0];
    case OUT_XN: return g->gx * p[3] + p[0];
    case OUT_YP: return g->gy * p[3] - p[1];
    default: return g->gy * p[3] + p[1];
    }
}

static unsigned outcode(const frame_geo *g, const double p[4]) {
    unsigned oc = 0;
    for (unsigned plane = 1; plane <= OUT_YN; plane <<= 1)
        if (!(plane_dist(g, plane, p) >= 0.0)) oc |= plane; /* NaN counts as outside */
    return oc;
}

/* A window coordinate in 1/256 px as int32. Clipping keeps vertices inside the guard band
 * (|x_w| <= 2^20 px, so |X| <= 2^28); only a clip that degenerates in rounding (w -> 0)
 * can leave a NaN or a value beyond that, and it is pinned to +-2^30 (NaN to 0) so that
 * the conversion stays defined (issue 16: UBSan in to_window). */
static int32_t snap_fixed(double v) {
    double s = sb_snap256(v);
    if (fabs(s) <= 1073741824.0) return (int32_t)s;
    return isnan(s) ? 0 : s > 0 ? 1073741824 : -1073741824;
}

static void to_window(const frame_geo *g, const cvert *c, sb_wvert *w) {
    double win[3];
    if (g->screen) {
        memcpy(win, c->p, sizeof win);
    } else {
        double ndc[3];
        sb_perspective_divide(c->p, ndc);
        sb_viewport(ndc, g->width, g->height, win);
    }
    w->X = snap_fixed(win[0]);
    w->Y = snap_fixed(win[1]);
    /* Depth: NaN stays NaN (the depth test rejects it); a finite value beyond float32
     * would make the conversion undefined. */
    w->z = (float)(fabs(win[2]) <= FLT_MAX ? win[2] : isnan(win[2]) ? win[2] : copysign(FLT_MAX, win[2]));
    for (int i = 0; i < 3; ++i) {
        w->nd[i] = c->n[i];
        w->n[i] = (float)c->n[i];
    }
    /* Only gouraud reads the vertex shade; computing it for every interpolant cost a pow
     * per vertex per frame with a specular term. */
    w->shade = g->vertex_shades ? (float)sb_shade_ref(g->scene, c->n) : 0.0f;
}

/* Whether the snapped triangle is drawn: not of zero area, and not a back face when those
 * are culled. */
static inline int drawn(const sb_soft *ctx, const frame_geo *g, uint32_t a, uint32_t b, uint32_t c) {
    int64_t s = sb_area2(&ctx->verts[a], &ctx->verts[b], &ctx->verts[c]);
    if (s == 0) return 0;                                  /* zero snapped area: dropped */
    if (s > 0 && g->scene->cull == SB_CULL_BACK) return 0; /* clockwise: back face */
    return 1;
}

static int push_tri(sb_soft *ctx, const frame_geo *g, uint32_t a, uint32_t b, uint32_t c, uint32_t flags) {
    if (!drawn(ctx, g, a, b, c)) return 0;
    if (sb_grow((void **)&ctx->tris, &ctx->tri_cap, ctx->tri_count + 1, sizeof(sb_tri))) return -1;
    sb_tri *t = &ctx->tris[ctx->tri_count++];
    t->v[0] = a;
    t->v[1] = b;
    t->v[2] = c;
    t->flags = flags;
    return 0;
}

static int push_vert(sb_soft *ctx, const frame_geo *g, const cvert *c, uint32_t *index) {
    if (sb_grow((void **)&ctx->verts, &ctx->vert_cap, ctx->vert_count + 1, sizeof(sb_wvert))) return -1;
    to_window(g, c, &ctx->verts[ctx->vert_count]);
    *index = (uint32_t)ctx->vert_count++;
    return 0;
}

/* Sutherland-Hodgman against the planes in `planes`: the polygon left of the triangle
 * `tri`, in poly[0 .. returned count). */
static int clip_polygon(const frame_geo *g, const cvert tri[3], unsigned planes, cvert poly[9]) {
    cvert buf[2][9];
    int n = 3, cur = 0;
    memcpy(buf[0], tri, 3 * sizeof(cvert));
    for (unsigned plane = 1; plane <= OUT_YN && n > 0; plane <<= 1) {
        if (!(planes & plane)) continue;
        const cvert *src = buf[cur];
        cvert *dst = buf[cur ^ 1];
        int m = 0;
        for (int i = 0; i < n; ++i) {
            const cvert *a = &src[i], *b = &src[(i + 1) % n];
            double da = plane_dist(g, plane, a->p), db = plane_dist(g, plane, b->p);
            if (da >= 0.0) dst[m++] = *a;
            if ((da >= 0.0) != (db >= 0.0)) {
                /* From the inside vertex: with the outside one far away, t is tiny and
                 * the new point keeps the inside vertex's digits. From the outside one,
                 * t -> 1 rounds to 1 and out + (in - out) cancels to 0 (issue 16: a
                 * vertex at 1e22 moved an edge to the origin). */
                const cvert *in = da >= 0.0 ? a : b, *out = da >= 0.0 ? b : a;
                double din = da >= 0.0 ? da : db, dout = da >= 0.0 ? db : da;
                double t = din / (din - dout);
                cvert *c = &dst[m++];
                double l = 0.0;
                for (int k = 0; k < 4; ++k) c->p[k] = in->p[k] + t * (out->p[k] - in->p[k]);
                for (int k = 0; k < 3; ++k) {
                    c->n[k] = in->n[k] + t * (out->n[k] - in->n[k]);
                    l += c->n[k] * c->n[k];
                }
                /* The new normal: linear at the clip parameter, normalized; where that
                 * vanishes (opposite normals) it takes the inside vertex's. */
                l = sqrt(l);
                for (int k = 0; k < 3; ++k) c->n[k] = l > 1e-12 ? c->n[k] / l : in->n[k];
            }
        }
        n = m;
        cur ^= 1;
    }
    memcpy(poly, buf[cur], (size_t)n * sizeof(cvert));
    return n;
}

/* The clipped polygon as a fan from its first vertex; each fan triangle is interpolated
 * as a triangle of its own (SPEC §1). */
static int clip_triangle(sb_soft *ctx, const frame_geo *g, const cvert in[3], unsigned planes) {
    cvert poly[9];
    int n = clip_polygon(g, in, planes, poly);
    if (n < 3) return 0;
    uint32_t idx[9];
    for (int i = 0; i < n; ++i)
        if (push_vert(ctx, g, &poly[i], &idx[i])) return -1;
    for (int i = 1; i + 1 < n; ++i)
        if (push_tri(ctx, g, idx[0], idx[i], idx[i + 1], SB_SKIP_CLIPPED)) return -1;
    return 0;
}

static frame_geo frame_geo_of(const sb_scene *scene, sb_interp interp, int width, int height) {
    frame_geo g = {scene,
                   width,
                   height,
                   scene->camera.kind == SB_CAMERA_SCREEN,
                   interp == SB_INTERP_GOURAUD,
                   SB_GUARD_PX / width,
                   SB_GUARD_PX / height};
    return g;
}

int sb_soft_clip_probe(const sb_scene *scene, int width, int height, const double p[3][4], const double n[3][3],
                       double out_p[9][4], double out_n[9][3]) {
    frame_geo g = frame_geo_of(scene, SB_INTERP_PHONG, width, height);
    cvert in[3], out[9];
    unsigned planes = 0;
    for (int v = 0; v < 3; ++v) {
        memcpy(in[v].p, p[v], sizeof in[v].p);
        memcpy(in[v].n, n[v], sizeof in[v].n);
        planes |= outcode(&g, in[v].p);
    }
    int count = clip_polygon(&g, in, planes, out);
    for (int v = 0; v < count; ++v) {
        memcpy(out_p[v], out[v].p, sizeof out[v].p);
        memcpy(out_n[v], out[v].n, sizeof out[v].n);
    }
    return count;
}

/* One mesh's vertices through the stages: model-view, projection, the normal, the outcode
 * and, inside every plane, the window vertex. Each vertex depends on itself only, so the
 * vertices are split among the pool's threads in contiguous ranges, and the values do not
 * depend on the split. */
typedef struct vert_job {
    const frame_geo *g;
    const sb_mesh *mesh;
    const double *mv, *nm;
    cvert *cv;        /* the mesh's first */
    uint8_t *outcode; /* the mesh's first */
    sb_wvert *verts;  /* the mesh's first */
} vert_job;

static void vert_range(const void *arg, int index, int count) {
    const vert_job *j = arg;
    const sb_mesh *mesh = j->mesh;
    const frame_geo *g = j->g;
    size_t n = mesh->vertex_count, lo = n * (size_t)index / (size_t)count, hi = n * (size_t)(index + 1) / (size_t)count;
    for (size_t i = lo; i < hi; ++i) {
        const double *p = mesh->positions + 3 * i;
        double ph[4] = {p[0], p[1], p[2], 1.0}, eye[4];
        cvert *c = &j->cv[i];
        sb_transform_point(j->mv, ph, eye);
        if (g->screen) memcpy(c->p, eye, sizeof eye);
        else sb_transform_point(g->scene->camera.proj, eye, c->p);
        sb_transform_normal(j->nm, mesh->normals + 3 * i, c->n);
        j->outcode[i] = (uint8_t)outcode(g, c->p);
        if (!j->outcode[i]) to_window(g, c, &j->verts[i]);
    }
}

/* Below this many vertices a mesh is not worth waking the pool for (one run costs tens of
 * microseconds; a vertex about 0.1). */
#define SB_VERT_SPLIT_MIN 4096

/* Mesh triangle t's window vertex indices (its mesh's vertices from `base` on) into v[];
 * returns its vertices' outcodes or'ed (0: wholly inside), or -1 when it lies wholly
 * outside one plane. */
static inline int tri_in(const sb_soft *ctx, const sb_mesh *mesh, size_t base, size_t t, uint32_t v[3]) {
    const uint32_t *ix = mesh->indices + 3 * t;
    uint32_t a = (uint32_t)(base + ix[0]), b = (uint32_t)(base + ix[1]), c = (uint32_t)(base + ix[2]);
    v[0] = a;
    v[1] = b;
    v[2] = c;
    unsigned oa = ctx->outcode[a], ob = ctx->outcode[b], oc = ctx->outcode[c];
    return oa & ob & oc ? -1 : (int)(oa | ob | oc);
}

/* Mesh triangle t (its vertices from `base` on) into ctx->tris: dropped when wholly outside one
 * plane, clipped when partly outside, else culled or kept (push_tri). */
static int assemble(sb_soft *ctx, const frame_geo *g, const sb_mesh *mesh, size_t base, size_t t) {
    uint32_t v[3];
    int any = tri_in(ctx, mesh, base, t, v);
    if (any < 0) return 0;
    if (!any) return push_tri(ctx, g, v[0], v[1], v[2], 0);
    const cvert *cv = (const cvert *)ctx->clip;
    cvert in[3] = {cv[v[0]], cv[v[1]], cv[v[2]]};
    return clip_triangle(ctx, g, in, (unsigned)any);
}

/* The triangles of a large mesh split among the pool's threads in contiguous ranges: each
 * thread keeps or culls the triangles wholly inside (as push_tri) into its part of
 * ctx->stage, in file order (drawn, as push_tri), and marks those that need clipping; then the calling thread
 * appends the parts in order, clipping the marked ones there (clipping makes vertices, whose
 * indices follow file order). So ctx->tris and ctx->verts are what the serial loop makes, to
 * the bit. */
#define SB_TRI_SPLIT_MIN 8192
#define SB_STAGE_CLIP UINT32_MAX /* a stage entry to clip: v[1] is the mesh triangle */
typedef struct tri_job {
    sb_soft *ctx;
    const frame_geo *g;
    const sb_mesh *mesh;
    size_t base;
    size_t *kept; /* per thread: its entries in ctx->stage from its range's first */
} tri_job;

static void tri_range(const void *arg, int index, int count) {
    const tri_job *j = arg;
    const sb_soft *ctx = j->ctx;
    size_t n = j->mesh->triangle_count, lo = n * (size_t)index / (size_t)count;
    size_t hi = n * (size_t)(index + 1) / (size_t)count, k = lo;
    sb_tri *out = ctx->stage;
    for (size_t t = lo; t < hi; ++t) {
        uint32_t v[3];
        int any = tri_in(ctx, j->mesh, j->base, t, v);
        if (any < 0) continue;
        if (any) {
            out[k++] = (sb_tri){{SB_STAGE_CLIP, (uint32_t)t, 0}, 0};
            continue;
        }
        uint32_t a = v[0], b = v[1], c = v[2];
        if (drawn(ctx, j->g, a, b, c)) out[k++] = (sb_tri){{a, b, c}, 0};
    }
    j->kept[index] = k - lo;
}

static int split_triangles(sb_soft *ctx, const frame_geo *g, const sb_mesh *mesh, size_t base, int threads) {
    size_t n = mesh->triangle_count;
    if (sb_grow((void **)&ctx->stage, &ctx->stage_cap, n, sizeof(sb_tri)) ||
        sb_grow((void **)&ctx->stage_kept, &ctx->stage_kept_cap, (size_t)threads, sizeof(size_t)))
        return -1;
    size_t *kept = ctx->stage_kept;
    tri_job job = {ctx, g, mesh, base, kept};
    sb_pool_run(&ctx->pool, tri_range, &job, threads);
    for (int i = 0; i < threads; ++i) {
        const sb_tri *part = ctx->stage + n * (size_t)i / (size_t)threads;
        if (sb_grow((void **)&ctx->tris, &ctx->tri_cap, ctx->tri_count + kept[i], sizeof(sb_tri))) return -1;
        for (size_t e = 0; e < kept[i]; ++e) {
            if (part[e].v[0] != SB_STAGE_CLIP) {
                ctx->tris[ctx->tri_count++] = part[e];
            } else if (assemble(ctx, g, mesh, base, part[e].v[1])) {
                return -1;
            }
        }
    }
    return 0;
}

int sb_geometry(sb_soft *ctx, const sb_scene *scene, sb_interp interp, int width, int height, int threads) {
    frame_geo g = frame_geo_of(scene, interp, width, height);
    size_t total = 0;
    ctx->triangles_in = 0;
    for (size_t m = 0; m < scene->mesh_count; ++m) {
        total += scene->meshes[m].vertex_count;
        ctx->triangles_in += scene->meshes[m].triangle_count;
    }
    if (sb_grow((void **)&ctx->verts, &ctx->vert_cap, total, sizeof(sb_wvert)) ||
        sb_grow((void **)&ctx->tris, &ctx->tri_cap, ctx->triangles_in, sizeof(sb_tri)))
        return -1;
    if (total > ctx->src_cap) {
        uint8_t *oc = realloc(ctx->outcode, total);
        if (oc) ctx->outcode = oc;
        double *cl = realloc(ctx->clip, total * sizeof(cvert));
        if (cl) ctx->clip = cl;
        if (!oc || !cl) return -1;
        ctx->src_cap = total;
    }
    cvert *cv = (cvert *)ctx->clip;
    ctx->vert_count = total;
    ctx->tri_count = 0;
    size_t base = 0;
    for (size_t m = 0; m < scene->mesh_count; ++m) {
        const sb_mesh *mesh = &scene->meshes[m];
        double mv[16], nm[9];
        sb_mat_mul(mv, scene->camera.view, mesh->model); /* model-view; the projection follows it */
        if (sb_mat_normal(nm, mv)) return -2;
        vert_job job = {&g, mesh, mv, nm, cv + base, ctx->outcode + base, ctx->verts + base};
        int split = mesh->vertex_count >= SB_VERT_SPLIT_MIN ? threads : 1;
        sb_pool_run(&ctx->pool, vert_range, &job, split);
        base += mesh->vertex_count;
    }
    base = 0;
    for (size_t m = 0; m < scene->mesh_count; ++m) {
        const sb_mesh *mesh = &scene->meshes[m];
        if (mesh->triangle_count >= SB_TRI_SPLIT_MIN && threads > 1) {
            if (split_triangles(ctx, &g, mesh, base, threads)) return -1;
        } else {
            for (size_t t = 0; t < mesh->triangle_count; ++t)
                if (assemble(ctx, &g, mesh, base, t)) return -1;
        }
        base += mesh->vertex_count;
    }
    return 0;
}
