/* pipelines/soft/soft_internal.h: what the soft path's files share (not its API). */
#ifndef SB_SOFT_INTERNAL_H
#define SB_SOFT_INTERNAL_H

#include <math.h>
#include <pthread.h>
#include <stddef.h>
#include <stdint.h>

#include "../shading.h"
#include "soft.h"

/* SPEC §1: fragments whose depths lie within this of each other may resolve either way
 * on lavapipe, so comparisons skip them. */
#define SB_DEPTH_TIE 1e-4f

/* Lighting in the form the span loops use (SPEC §2). */
typedef struct sb_light_f {
    float ka, kd, ks, shininess;
    float l[3], h[3];
    int use_kd, use_ks; /* a term whose coefficient is 0 is not computed */
    /* The specular power's plan (sb_pow_plan): an integer shininess n in [1, 1024] is
     * raised by binary powering in double (vpowi), any other by exp2(s log2 x) (vpow01). */
    unsigned pow_n; /* n, or 0 */
    float pow_x0;   /* below it x^n rounds to 0 in float */
} sb_light_f;

void sb_light_setup(const sb_scene *scene, sb_light_f *out);
/* *n = s when s is an integer in [1, SB_POW_INT_MAX], else 0; *x0 the largest float with
 * x0 <= 2^(-150/n), so that x < x0 gives x^n < 2^-150, which rounds to 0 in float. */
#define SB_POW_INT_MAX 1024u
void sb_pow_plan(float s, unsigned *n, float *x0);

static inline float sb_shade_terms(const sb_light_f *lt, float nl, float nh);

/* A window-space vertex after the transform stages and snapping. */
typedef struct sb_wvert {
    int32_t X, Y; /* window position in 1/256 px (SPEC §1) */
    float z;      /* window depth */
    float shade;  /* the vertex shade, for gouraud */
    float n[3];   /* unit eye-space normal */
    double nd[3]; /* the same in double, for the double references */
} sb_wvert;

/* Twice the signed area of the snapped triangle a, b, c, y down: negative is
 * counter-clockwise in the upright image, which is the front face (SPEC §1); for a triangle
 * sorted by y, positive when V1 is right of the long edge. */
static inline int64_t sb_area2(const sb_wvert *a, const sb_wvert *b, const sb_wvert *c) {
    return ((int64_t)b->X - a->X) * ((int64_t)c->Y - a->Y) - ((int64_t)c->X - a->X) * ((int64_t)b->Y - a->Y);
}

/* The first pixel index whose centre k + 1/2 is at or past X (1/256 px): ceil((X - 128) /
 * 256), by an arithmetic shift (floor). Rows and columns alike. */
static inline int64_t sb_centre_ceil(int64_t X) { return (X - 128 + 255) >> 8; }

/* A triangle ready to rasterize: indices into the window vertices. */
typedef struct sb_tri {
    uint32_t v[3];
    uint32_t flags; /* SB_SKIP_CLIPPED when made by clipping */
} sb_tri;

/* Per-thread counters of a frame, one cache line each. */
typedef struct sb_thread_stats {
    size_t spans, span_pixels;
    char pad[64 - 2 * sizeof(size_t)];
} sb_thread_stats;

/* The worker pool (pool.c): `worker_count` threads made once per thread count; a run
 * calls fn(arg, index, count) for index 0 .. count-1, index 0 on the calling thread. */
typedef void (*sb_pool_fn)(const void *arg, int index, int count);
typedef struct sb_pool {
    pthread_t *workers;
    int worker_count;
    pthread_mutex_t mutex;
    pthread_cond_t wake, done;
    unsigned generation;
    int pending;
    int quit;
    sb_pool_fn fn; /* the job of the current generation */
    const void *arg;
    int count;
} sb_pool;

void sb_pool_init(sb_pool *pool);
void sb_pool_destroy(sb_pool *pool);
/* Makes `count` worker threads (0: none), if that is not what runs; -1 on failure. */
int sb_pool_start(sb_pool *pool, int count);
/* Runs fn on `count` threads (count <= worker_count + 1) and returns when all are done. */
void sb_pool_run(sb_pool *pool, sb_pool_fn fn, const void *arg, int count);

struct sb_soft {
    int threads_cap; /* 0: all cores */
    int threads;     /* threads in use */
    int width, height;
    size_t pixel_cap;
    float *shade, *depth, *normals;
    uint8_t *covered, *skip;
    size_t normals_cap;
    /* geometry, reused across frames */
    sb_wvert *verts;
    size_t vert_count, vert_cap;
    uint8_t *outcode; /* per source vertex: bit0 behind near plane, bit1 outside guard band */
    double *clip;     /* per source vertex clip coordinates, 4 each */
    size_t src_cap;
    sb_tri *tris;
    size_t tri_count, tri_cap;
    sb_tri *stage;      /* the threads' triangles before they are appended in order (clip.c) */
    size_t *stage_kept; /* per thread: how many it staged */
    size_t stage_cap, stage_kept_cap;
    size_t triangles_in;
    sb_pool pool;
    unsigned last_flags;
    sb_thread_stats *stats; /* one per thread in use */
    size_t stats_cap;
    /* Triangles by row block, in file order: block b's are bucket_tris[bucket_start[b] ..
     * bucket_start[b + 1]) (rebuilt each frame into the same buffers). */
    uint32_t *bucket_start, *bucket_tris, *bucket_range;
    size_t bucket_start_cap, bucket_cap, bucket_range_cap;
    /* The blocks in the order the threads take them: most triangles first (bucket.c). */
    uint32_t *block_order;
    uint64_t *block_key; /* its sort keys */
    size_t block_order_cap, block_key_cap;
    /* Per thread: the EA edges of recently drawn triangles by vertex pair, shared by the
     * two triangles of an edge and carried from block to block (raster.c; SB_EA_CACHE
     * entries each, made once). */
    void **ea_cache;
    int ea_cache_count;
    unsigned frame_no;
    int ea_cache_off;   /* sb_soft_set_ea_cache(ctx, 0) */
    int phong_pack_off; /* sb_soft_set_phong_pack(ctx, 0) */
};

/* Grows *p to hold `need` elements of `elem` bytes (capacity doubling); -1 on failure. */
int sb_grow(void **p, size_t *cap, size_t need, size_t elem);
/* The frame's geometry (clip.c): vertices transformed, clipped at the near plane and the
 * guard band, snapped, culled, into ctx->verts and ctx->tris. The vertices of large meshes
 * are split among `threads` threads of ctx->pool (started with threads - 1 workers), and so
 * are the triangles of large meshes, appended and clipped in file order (split_triangles). -1: out of memory, -2: a
 * singular model-view. */
int sb_geometry(sb_soft *ctx, const sb_scene *scene, sb_interp interp, int width, int height, int threads);
/* Buckets ctx->tris by the SB_ROW_BLOCK-row blocks they overlap, and orders the blocks
 * for the threads, the longest bucket first (bucket.c); -1 on failure. */
int sb_bucket_triangles(sb_soft *ctx);

/* The rasterizer's job for one frame (raster.c): what it reads and writes, and nothing
 * else of the context. */
typedef struct sb_raster_job {
    /* the frame's triangles, their window vertices, and the triangles by row block:
     * block b's are bucket_tris[bucket_start[b] .. bucket_start[b + 1]) */
    const sb_tri *tris;
    const sb_wvert *verts;
    const uint32_t *bucket_start, *bucket_tris;
    /* The threads take blocks block_order[0], [1], ... as they finish the one before
     * (*next_block counts them out), so that a frame whose triangles crowd into a few
     * blocks keeps both threads busy; longest bucket first, so that what is left at the
     * end is short. Nothing a row computes depends on its thread (sb_raster_rows). */
    const uint32_t *block_order;
    int block_count;
    int *next_block;
    /* the image, W x H; normals and skip are NULL unless the flags ask for them */
    int width, height;
    float *shade, *depth, *normals;
    uint8_t *skip;
    /* what to draw */
    const sb_scene *scene;
    sb_interp interp;
    unsigned flags;
    sb_light_f light;
    const struct sb_span_kernels *kernels;
    /* per thread: the frame's counters and the EA edge cache (none past ea_cache_count) */
    sb_thread_stats *stats;
    void *const *ea_cache;
    int ea_cache_count;
    unsigned frame_no; /* marks the cache entries of this frame */
    int phong_pack;    /* phong's packed path allowed (raster.c) */
} sb_raster_job;

/* Thread `index` of `count` rasterizes blocks of SB_ROW_BLOCK rows as it takes them
 * (job->block_order), block by block: a block's rows are cleared, then every triangle
 * over the block is drawn on them, in file order, while they are in the cache. */
#ifndef SB_ROW_BLOCK
#define SB_ROW_BLOCK 32
#endif
void sb_raster_rows(const sb_raster_job *job, int index, int count);
/* The size of one thread's EA edge cache (ctx->ea_cache[i]). */
size_t sb_raster_ea_cache_bytes(void);

static inline float sb_shade_terms(const sb_light_f *lt, float nl, float nh) {
    float v = lt->ka;
    if (lt->use_kd) v += lt->kd * (nl > 0.0f ? nl : 0.0f);
    if (lt->use_ks && nh > 0.0f) v += lt->ks * powf(nh, lt->shininess);
    return v;
}

#endif
