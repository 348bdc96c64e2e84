/* The soft path's frame: the seed's transform stages per vertex, near-plane and
 * guard-band clipping, snapping, culling, then the rasterizer on a worker pool. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "soft_internal.h"
#include "span.h"
#include "stages.h"

/* Clip planes, as bits of a vertex's outcode. The guard band keeps window positions
 * within +-2^20 px so that 1/256-px integers and their edge products fit in int64. */
enum { OUT_NEAR = 1, OUT_XP = 2, OUT_XN = 4, OUT_YP = 8, OUT_YN = 16 };
#define SB_GUARD_PX 1048576.0 /* 2^20 */

static int cpu_count(void) {
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)n : 1;
}

/* --------------------------------------------------------------- the pool */

static void *worker_main(void *arg);

typedef struct worker_arg {
    sb_soft *ctx;
    int index;
} worker_arg;


static void pool_stop(sb_soft *ctx) {
    if (!ctx->worker_count) return;
    pthread_mutex_lock(&ctx->mutex);
    ctx->quit = 1;
    pthread_cond_broadcast(&ctx->wake);
    pthread_mutex_unlock(&ctx->mutex);
    for (int i = 0; i < ctx->worker_count; ++i) pthread_join(ctx->workers[i], NULL);
    free(ctx->workers);
    ctx->workers = NULL;
    ctx->worker_count = 0;
    ctx->quit = 0;
}

static int pool_start(sb_soft *ctx, int count) {
    if (ctx->worker_count == count) return 0;
    pool_stop(ctx);
    if (count == 0) return 0;
    ctx->workers = calloc((size_t)count, sizeof *ctx->workers);
    worker_arg *args = calloc((size_t)count, sizeof *args);
    if (!ctx->workers || !args) {
        free(ctx->workers);
        free(args);
        ctx->workers = NULL;
        return -1;
    }
    for (int i = 0; i < count; ++i) {
        args[i].ctx = ctx;
        args[i].index = i + 1;
        if (pthread_create(&ctx->workers[i], NULL, worker_main, &args[i]) != 0) {
            ctx->worker_count = i;
            pool_stop(ctx);
            free(args);
            return -1;
        }
        ctx->worker_count = i + 1;
    }
    /* Workers copy their argument before the first job; wait for that. */
    pthread_mutex_lock(&ctx->mutex);
    while (ctx->pending < count) pthread_cond_wait(&ctx->done, &ctx->mutex);
    ctx->pending = 0;
    pthread_mutex_unlock(&ctx->mutex);
    free(args);
    return 0;
}

static void *worker_main(void *arg) {
    worker_arg a = *(worker_arg *)arg;
    sb_soft *ctx = a.ctx;
    pthread_mutex_lock(&ctx->mutex);
    unsigned seen = ctx->generation;
    ctx->pending++;
    pthread_cond_signal(&ctx->done);
    for (;;) {
        while (!ctx->quit && ctx->generation == seen) pthread_cond_wait(&ctx->wake, &ctx->mutex);
        if (ctx->quit) break;
        seen = ctx->generation;
        const sb_raster_job *job = ctx->job;
        pthread_mutex_unlock(&ctx->mutex);
        if (a.index < job->thread_count) sb_raster_rows(job, a.index, job->thread_count);
        pthread_mutex_lock(&ctx->mutex);
        if (--ctx->pending == 0) pthread_cond_signal(&ctx->done);
    }
    pthread_mutex_unlock(&ctx->mutex);
    return NULL;
}

static void pool_run(sb_soft *ctx, const sb_raster_job *job) {
    if (job->thread_count > 1) {
        pthread_mutex_lock(&ctx->mutex);
        ctx->job = job;
        ctx->pending = ctx->worker_count;
        ctx->generation++;
        pthread_cond_broadcast(&ctx->wake);
        pthread_mutex_unlock(&ctx->mutex);
    }
    sb_raster_rows(job, 0, job->thread_count);
    if (job->thread_count > 1) {
        pthread_mutex_lock(&ctx->mutex);
        while (ctx->pending > 0) pthread_cond_wait(&ctx->done, &ctx->mutex);
        pthread_mutex_unlock(&ctx->mutex);
    }
}

/* ------------------------------------------------------------ the context */

sb_soft *sb_soft_create(void) {
    sb_soft *ctx = calloc(1, sizeof *ctx);
    if (!ctx) return NULL;
    pthread_mutex_init(&ctx->mutex, NULL);
    pthread_cond_init(&ctx->wake, NULL);
    pthread_cond_init(&ctx->done, NULL);
    return ctx;
}

void sb_soft_destroy(sb_soft *ctx) {
    if (!ctx) return;
    pool_stop(ctx);
    pthread_mutex_destroy(&ctx->mutex);
    pthread_cond_destroy(&ctx->wake);
    pthread_cond_destroy(&ctx->done);
    free(ctx->shade);
    free(ctx->depth);
    free(ctx->normals);
    free(ctx->covered);
    free(ctx->skip);
    free(ctx->verts);
    free(ctx->outcode);
    free(ctx->clip);
    free(ctx->tris);
    free(ctx->stats);
    free(ctx->bucket_start);
    free(ctx->bucket_tris);
    free(ctx->bucket_range);
    for (int i = 0; i < ctx->ea_cache_count; ++i) free(ctx->ea_cache[i]);
    free(ctx->ea_cache);
    free(ctx);
}

void sb_soft_set_threads(sb_soft *ctx, int threads) { ctx->threads_cap = threads > 0 ? threads : 0; }

int sb_soft_threads(const sb_soft *ctx) {
    return ctx->threads_cap > 0 ? ctx->threads_cap : cpu_count();
}

static int grow(void **p, size_t *cap, size_t need, size_t elem) {
    if (need <= *cap) return 0;
    size_t n = *cap ? *cap : 64;
    while (n < need) n *= 2;
    void *q = realloc(*p, n * elem);
    if (!q) return -1;
    *p = q;
    *cap = n;
    return 0;
}

static int ensure_pixels(sb_soft *ctx, int w, int h, unsigned flags) {
    size_t n = (size_t)w * (size_t)h;
    if (n > ctx->pixel_cap) {
        float *s = realloc(ctx->shade, n * sizeof(float));
        if (s) ctx->shade = s;
        float *d = realloc(ctx->depth, n * sizeof(float));
        if (d) ctx->depth = d;
        uint8_t *c = realloc(ctx->covered, n);
        if (c) ctx->covered = c;
        uint8_t *k = realloc(ctx->skip, n);
        if (k) ctx->skip = k;
        if (!s || !d || !c || !k) return -1;
        ctx->pixel_cap = n;
    }
    if ((flags & SB_SOFT_NORMALS) && ctx->normals_cap < n) {
        float *m = realloc(ctx->normals, 3 * n * sizeof(float));
        if (!m) return -1;
        ctx->normals = m;
        ctx->normals_cap = n;
    }
    ctx->width = w;
    ctx->height = h;
    return 0;
}

/* ------------------------------------------------------------- geometry */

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

static void to_window(const frame_geo *g, const cvert *c, sb_wvert *w) {
    double win[3];
    if (g->screen) {
        memcpy(win, c->p, sizeof win);
    } else {
        double ndc[3];
        sb_perspective_divide(c->p, ndc);
        sb_viewport(ndc, g->width, g->height, win);
    }
    w->X = (int32_t)sb_snap256(win[0]);
    w->Y = (int32_t)sb_snap256(win[1]);
    w->z = (float)win[2];
    for (int i = 0; i < 3; ++i) {
        w->nd[i] = c->n[i];
        w->n[i] = (float)c->n[i];
    }
    /* Only gouraud reads the vertex shade; computing it for every interpolant cost a pow
     * per vertex per frame with a specular term. */
    w->shade = g->vertex_shades ? (float)sb_shade_ref(g->scene, c->n) : 0.0f;
}

/* Signed area (twice) of the snapped triangle, y down: negative is counter-clockwise
 * in the upright image, which is the front face (SPEC §1). */
static int64_t area2(const sb_wvert *a, const sb_wvert *b, const sb_wvert *c) {
    return ((int64_t)b->X - a->X) * ((int64_t)c->Y - a->Y) -
           ((int64_t)c->X - a->X) * ((int64_t)b->Y - a->Y);
}

static int push_tri(sb_soft *ctx, const frame_geo *g, uint32_t a, uint32_t b, uint32_t c,
                    uint32_t flags) {
    int64_t s = area2(&ctx->verts[a], &ctx->verts[b], &ctx->verts[c]);
    if (s == 0) return 0;                                  /* zero snapped area: dropped */
    if (s > 0 && g->scene->cull == SB_CULL_BACK) return 0; /* clockwise: back face */
    if (grow((void **)&ctx->tris, &ctx->tri_cap, ctx->tri_count + 1, sizeof(sb_tri))) return -1;
    sb_tri *t = &ctx->tris[ctx->tri_count++];
    t->v[0] = a;
    t->v[1] = b;
    t->v[2] = c;
    t->flags = flags;
    return 0;
}

static int push_vert(sb_soft *ctx, const frame_geo *g, const cvert *c, uint32_t *index) {
    if (grow((void **)&ctx->verts, &ctx->vert_cap, ctx->vert_count + 1, sizeof(sb_wvert)))
        return -1;
    to_window(g, c, &ctx->verts[ctx->vert_count]);
    *index = (uint32_t)ctx->vert_count++;
    return 0;
}

/* Sutherland-Hodgman against the planes in `planes`, then a fan from the first vertex;
 * each fan triangle is interpolated as a triangle of its own (SPEC §1). */
static int clip_triangle(sb_soft *ctx, const frame_geo *g, const cvert in[3], unsigned planes) {
    cvert buf[2][9];
    int n = 3, cur = 0;
    memcpy(buf[0], in, 3 * sizeof(cvert));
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
                double t = da / (da - db);
                cvert *c = &dst[m++];
                double l = 0.0;
                for (int k = 0; k < 4; ++k) c->p[k] = a->p[k] + t * (b->p[k] - a->p[k]);
                for (int k = 0; k < 3; ++k) {
                    c->n[k] = a->n[k] + t * (b->n[k] - a->n[k]);
                    l += c->n[k] * c->n[k];
                }
                /* The new normal: linear at the clip parameter, normalized; where that
                 * vanishes (opposite normals) it takes the inside vertex's. */
                l = sqrt(l);
                for (int k = 0; k < 3; ++k)
                    c->n[k] = l > 1e-12 ? c->n[k] / l : (da >= 0.0 ? a->n[k] : b->n[k]);
            }
        }
        n = m;
        cur ^= 1;
    }
    if (n < 3) return 0;
    uint32_t idx[9];
    for (int i = 0; i < n; ++i)
        if (push_vert(ctx, g, &buf[cur][i], &idx[i])) return -1;
    for (int i = 1; i + 1 < n; ++i)
        if (push_tri(ctx, g, idx[0], idx[i], idx[i + 1], SB_SKIP_CLIPPED)) return -1;
    return 0;
}

static int geometry(sb_soft *ctx, const sb_scene *scene, sb_interp interp, int width, int height) {
    frame_geo g = {scene, width, height, scene->camera.kind == SB_CAMERA_SCREEN,
                   interp == SB_INTERP_GOURAUD, SB_GUARD_PX / width, SB_GUARD_PX / height};
    size_t total = 0;
    ctx->triangles_in = 0;
    for (size_t m = 0; m < scene->mesh_count; ++m) {
        total += scene->meshes[m].vertex_count;
        ctx->triangles_in += scene->meshes[m].triangle_count;
    }
    if (grow((void **)&ctx->verts, &ctx->vert_cap, total, sizeof(sb_wvert)) ||
        grow((void **)&ctx->tris, &ctx->tri_cap, ctx->triangles_in, sizeof(sb_tri)))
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
        double mv[16], mvp[16], nm[9];
        sb_mat_mul(mv, scene->camera.view, mesh->model);          /* model-view */
        if (g.screen) memcpy(mvp, mv, sizeof mvp);
        else sb_mat_mul(mvp, scene->camera.proj, mv);              /* projection */
        if (sb_mat_normal(nm, mv)) return -2;
        for (size_t i = 0; i < mesh->vertex_count; ++i) {
            const double *p = mesh->positions + 3 * i;
            double ph[4] = {p[0], p[1], p[2], 1.0}, eye[4];
            cvert *c = &cv[base + i];
            sb_transform_point(mv, ph, eye);
            if (g.screen) memcpy(c->p, eye, sizeof eye);
            else sb_transform_point(scene->camera.proj, eye, c->p);
            sb_transform_normal(nm, mesh->normals + 3 * i, c->n);
            ctx->outcode[base + i] = (uint8_t)outcode(&g, c->p);
            if (!ctx->outcode[base + i]) to_window(&g, c, &ctx->verts[base + i]);
        }
        base += mesh->vertex_count;
    }
    base = 0;
    for (size_t m = 0; m < scene->mesh_count; ++m) {
        const sb_mesh *mesh = &scene->meshes[m];
        for (size_t t = 0; t < mesh->triangle_count; ++t) {
            const uint32_t *ix = mesh->indices + 3 * t;
            uint32_t a = (uint32_t)(base + ix[0]), b = (uint32_t)(base + ix[1]),
                     c = (uint32_t)(base + ix[2]);
            unsigned oa = ctx->outcode[a], ob = ctx->outcode[b], oc = ctx->outcode[c];
            if (oa & ob & oc) continue; /* wholly outside one plane */
            int rc;
            if (!(oa | ob | oc)) {
                rc = push_tri(ctx, &g, a, b, c, 0);
            } else {
                cvert in[3] = {cv[a], cv[b], cv[c]};
                rc = clip_triangle(ctx, &g, in, oa | ob | oc);
            }
            if (rc) return -1;
        }
        base += mesh->vertex_count;
    }
    return 0;
}

/* ---------------------------------------------------------------- frames */

/* The rows [j0, j1) a triangle covers at most, clipped to the image (rows whose centre
 * y_c = j + 1/2 satisfies y_min <= y_c < y_max). */
static inline int tri_rows(const sb_soft *ctx, const sb_tri *t, int *j0, int *j1) {
    int32_t y0 = ctx->verts[t->v[0]].Y, y1 = ctx->verts[t->v[1]].Y, y2 = ctx->verts[t->v[2]].Y;
    int32_t lo = y0 < y1 ? y0 : y1, hi = y0 < y1 ? y1 : y0;
    if (y2 < lo) lo = y2;
    if (y2 > hi) hi = y2;
    /* ceil((Y - 128) / 256) with an arithmetic shift (floor) */
    int64_t a = ((int64_t)lo - 128 + 255) >> 8, b = ((int64_t)hi - 128 + 255) >> 8;
    if (a < 0) a = 0;
    if (b > ctx->height) b = ctx->height;
    *j0 = (int)a;
    *j1 = (int)b;
    return a < b;
}

/* Buckets the triangles by the row blocks they overlap, in file order (a counting sort
 * into buffers reused across frames; the first pass keeps each triangle's block range in
 * bucket_range). */
static int bucket_triangles(sb_soft *ctx) {
    size_t blocks = (size_t)(ctx->height + SB_ROW_BLOCK - 1) / SB_ROW_BLOCK;
    if (grow((void **)&ctx->bucket_start, &ctx->bucket_start_cap, blocks + 2, sizeof(uint32_t)) ||
        grow((void **)&ctx->bucket_range, &ctx->bucket_range_cap, ctx->tri_count + 1, sizeof(uint32_t)))
        return -1;
    uint32_t *start = ctx->bucket_start, *range = ctx->bucket_range;
    memset(start, 0, (blocks + 2) * sizeof(uint32_t));
    size_t total = 0;
    for (size_t i = 0; i < ctx->tri_count; ++i) {
        int j0, j1;
        if (!tri_rows(ctx, &ctx->tris[i], &j0, &j1)) {
            range[i] = 0; /* no block */
            continue;
        }
        uint32_t b0 = (uint32_t)(j0 / SB_ROW_BLOCK), b1 = (uint32_t)((j1 - 1) / SB_ROW_BLOCK);
        range[i] = (b0 << 16) | (b1 - b0 + 1); /* at most 16384 blocks: both fit in 16 bits */
        for (uint32_t b = b0; b <= b1; ++b) start[b + 2]++;
        total += b1 - b0 + 1;
    }
    if (total > UINT32_MAX || grow((void **)&ctx->bucket_tris, &ctx->bucket_cap, total + 1,
                                   sizeof(uint32_t)))
        return -1;
    for (size_t b = 2; b < blocks + 2; ++b) start[b] += start[b - 1];
    /* start[b + 1] is now where block b's list begins; fill it, moving it to its end */
    uint32_t *out = ctx->bucket_tris;
    for (size_t i = 0; i < ctx->tri_count; ++i) {
        uint32_t b0 = range[i] >> 16, nb = range[i] & 0xFFFFu;
        for (uint32_t b = b0; b < b0 + nb; ++b) out[start[b + 1]++] = (uint32_t)i;
    }
    return 0;
}

sb_status sb_soft_render(sb_soft *ctx, const sb_scene *scene, sb_interp interp, int width,
                         int height, unsigned flags) {
    if (width < 1 || height < 1 || width > 16384 || height > 16384) return SB_ERR_SIZE;
    if ((unsigned)interp >= SB_INTERP_COUNT) return SB_ERR_SCENE;
    if (ensure_pixels(ctx, width, height, flags)) return SB_ERR_NOMEM;
    int rc = geometry(ctx, scene, interp, width, height);
    if (rc == -1) return SB_ERR_NOMEM;
    if (rc == -2) return SB_ERR_SCENE;
    if (bucket_triangles(ctx)) return SB_ERR_NOMEM;
    sb_raster_job job;
    job.ctx = ctx;
    job.scene = scene;
    job.interp = interp;
    job.flags = flags;
    sb_light_setup(scene, &job.light);
    int threads = sb_soft_threads(ctx);
    int max_threads = (height + SB_ROW_BLOCK - 1) / SB_ROW_BLOCK;
    if (threads > max_threads) threads = max_threads;
    if (pool_start(ctx, threads - 1)) threads = 1;
    if (grow((void **)&ctx->stats, &ctx->stats_cap, (size_t)threads, sizeof(sb_thread_stats)))
        return SB_ERR_NOMEM;
    if ((interp == SB_INTERP_EA || interp == SB_INTERP_EA_DIRECT) && ctx->ea_cache_count < threads) {
        void **c = realloc(ctx->ea_cache, (size_t)threads * sizeof *c);
        if (!c) return SB_ERR_NOMEM;
        ctx->ea_cache = c;
        for (; ctx->ea_cache_count < threads; ++ctx->ea_cache_count) {
            c[ctx->ea_cache_count] = calloc(1, sb_raster_ea_cache_bytes());
            if (!c[ctx->ea_cache_count]) return SB_ERR_NOMEM;
        }
    }
    if (++ctx->frame_no == 0) { /* wrapped: frame 0 marks an empty cache entry */
        for (int i = 0; i < ctx->ea_cache_count; ++i) memset(ctx->ea_cache[i], 0, sb_raster_ea_cache_bytes());
        ctx->frame_no = 1;
    }
    job.kernels = sb_span_kernels_get();
    job.thread_count = threads;
    ctx->threads = threads;
    pool_run(ctx, &job);
    ctx->last_flags = flags;
    return SB_OK;
}

void sb_soft_get_frame(sb_soft *ctx, sb_soft_frame *out) {
    size_t n = (size_t)ctx->width * ctx->height;
    int normals = (ctx->last_flags & SB_SOFT_NORMALS) != 0, skip = (ctx->last_flags & SB_SOFT_SKIP) != 0;
    for (size_t i = 0; i < n; ++i) {
        ctx->covered[i] = ctx->depth[i] < 1.0f; /* only fragments with z < 1 are stored */
        if (!ctx->covered[i]) {
            ctx->shade[i] = 0.0f;
            if (normals) ctx->normals[3 * i] = ctx->normals[3 * i + 1] = ctx->normals[3 * i + 2] = 0.0f;
            if (skip) ctx->skip[i] = 0;
        }
    }
    out->width = ctx->width;
    out->height = ctx->height;
    out->shade = ctx->shade;
    out->covered = ctx->covered;
    out->depth = ctx->depth;
    out->normals = normals ? ctx->normals : NULL;
    out->skip = skip ? ctx->skip : NULL;
    out->triangles_in = ctx->triangles_in;
    out->triangles_drawn = ctx->tri_count;
}

void sb_soft_last_spans(const sb_soft *ctx, size_t *spans, size_t *span_pixels) {
    size_t s = 0, p = 0;
    for (int i = 0; i < ctx->threads && ctx->stats; ++i) {
        s += ctx->stats[i].spans;
        p += ctx->stats[i].span_pixels;
    }
    *spans = s;
    *span_pixels = p;
}

/* ------------------------------------------------------------ dispatch */

static const sb_span_kernels *kernels_in_use;
static pthread_once_t kernels_once = PTHREAD_ONCE_INIT;

static void kernels_pick(void) {
    const char *env = getenv("SB_SIMD");
    int force_scalar = env && strcmp(env, "scalar") == 0;
    kernels_in_use = &sb_span_kernels_scalar;
#if defined(__x86_64__) || defined(__i386__)
    __builtin_cpu_init();
    if (!force_scalar && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))
        kernels_in_use = &sb_span_kernels_avx2;
#else
    (void)force_scalar;
#endif
}

const sb_span_kernels *sb_span_kernels_get(void) {
    pthread_once(&kernels_once, kernels_pick);
    return kernels_in_use;
}

const char *sb_soft_simd_level(void) { return sb_span_kernels_get()->name; }
