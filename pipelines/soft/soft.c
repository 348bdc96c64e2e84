/* The soft path's context and frame: the buffers (reused across frames), then per frame
 * the geometry (clip.c), the row-block buckets (bucket.c) and the rasterizer (raster.c)
 * on the worker pool (pool.c). */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "soft_internal.h"
#include "span.h"

static int cpu_count(void) {
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)n : 1;
}

/* ------------------------------------------------------------ the context */

sb_soft *sb_soft_create(void) {
    sb_soft *ctx = calloc(1, sizeof *ctx);
    if (!ctx) return NULL;
    sb_pool_init(&ctx->pool);
    return ctx;
}

void sb_soft_destroy(sb_soft *ctx) {
    if (!ctx) return;
    sb_pool_destroy(&ctx->pool);
    free(ctx->shade);
    free(ctx->depth);
    free(ctx->normals);
    free(ctx->covered);
    free(ctx->skip);
    free(ctx->verts);
    free(ctx->outcode);
    free(ctx->clip);
    free(ctx->tris);
    free(ctx->stage);
    free(ctx->stage_kept);
    free(ctx->stats);
    free(ctx->bucket_start);
    free(ctx->bucket_tris);
    free(ctx->bucket_range);
    free(ctx->block_order);
    free(ctx->block_key);
    for (int i = 0; i < ctx->ea_cache_count; ++i) free(ctx->ea_cache[i]);
    free(ctx->ea_cache);
    free(ctx);
}

void sb_soft_set_threads(sb_soft *ctx, int threads) { ctx->threads_cap = threads > 0 ? threads : 0; }

void sb_soft_set_ea_cache(sb_soft *ctx, int enabled) { ctx->ea_cache_off = !enabled; }
void sb_soft_set_phong_pack(sb_soft *ctx, int enabled) { ctx->phong_pack_off = !enabled; }

int sb_soft_threads(const sb_soft *ctx) { return ctx->threads_cap > 0 ? ctx->threads_cap : cpu_count(); }

int sb_grow(void **p, size_t *cap, size_t need, size_t elem) {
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

/* ---------------------------------------------------------------- frames */

/* The pool's job: thread `index` of `count` rasterizes its row blocks. */
static void raster_rows(const void *job, int index, int count) { sb_raster_rows(job, index, count); }

sb_status sb_soft_render(sb_soft *ctx, const sb_scene *scene, sb_interp interp, int width, int height, unsigned flags) {
    if (width < 1 || height < 1 || width > 16384 || height > 16384) return SB_ERR_SIZE;
    if ((unsigned)interp >= SB_INTERP_COUNT) return SB_ERR_SCENE;
    if (ensure_pixels(ctx, width, height, flags)) return SB_ERR_NOMEM;
    int threads = sb_soft_threads(ctx);
    int max_threads = (height + SB_ROW_BLOCK - 1) / SB_ROW_BLOCK;
    if (threads > max_threads) threads = max_threads;
    if (sb_pool_start(&ctx->pool, threads - 1)) threads = 1;
    int rc = sb_geometry(ctx, scene, interp, width, height, threads);
    if (rc == -1) return SB_ERR_NOMEM;
    if (rc == -2) return SB_ERR_SCENE;
    if (sb_bucket_triangles(ctx)) return SB_ERR_NOMEM;
    if (sb_grow((void **)&ctx->stats, &ctx->stats_cap, (size_t)threads, sizeof(sb_thread_stats))) return SB_ERR_NOMEM;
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
    int next_block = 0;
    sb_raster_job job = {
        .tris = ctx->tris,
        .verts = ctx->verts,
        .bucket_start = ctx->bucket_start,
        .bucket_tris = ctx->bucket_tris,
        .block_order = ctx->block_order,
        .block_count = (height + SB_ROW_BLOCK - 1) / SB_ROW_BLOCK,
        .next_block = &next_block,
        .width = width,
        .height = height,
        .shade = ctx->shade,
        .depth = ctx->depth,
        .normals = (flags & SB_SOFT_NORMALS) ? ctx->normals : NULL,
        .skip = (flags & SB_SOFT_SKIP) ? ctx->skip : NULL,
        .scene = scene,
        .interp = interp,
        .flags = flags,
        .kernels = sb_span_kernels_get(),
        .stats = ctx->stats,
        .ea_cache = ctx->ea_cache,
        .ea_cache_count = ctx->ea_cache_off ? 0 : ctx->ea_cache_count,
        .frame_no = ctx->frame_no,
        .phong_pack = !ctx->phong_pack_off,
    };
    sb_light_setup(scene, &job.light);
    ctx->threads = threads;
    sb_pool_run(&ctx->pool, raster_rows, &job, threads);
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
