/* The triangles of a frame by row block (SB_ROW_BLOCK rows), in file order, so that each
 * thread draws a block's triangles while the block's rows are in its cache (raster.c). */
#include <stdlib.h>
#include <string.h>

#include "soft_internal.h"

/* The rows [j0, j1) a triangle covers at most, clipped to the image (rows whose centre
 * y_c = j + 1/2 satisfies y_min <= y_c < y_max). */
static inline int tri_rows(const sb_soft *ctx, const sb_tri *t, int *j0, int *j1) {
    int32_t y0 = ctx->verts[t->v[0]].Y, y1 = ctx->verts[t->v[1]].Y, y2 = ctx->verts[t->v[2]].Y;
    int32_t lo = y0 < y1 ? y0 : y1, hi = y0 < y1 ? y1 : y0;
    if (y2 < lo) lo = y2;
    if (y2 > hi) hi = y2;
    int64_t a = sb_centre_ceil(lo), b = sb_centre_ceil(hi);
    if (a < 0) a = 0;
    if (b > ctx->height) b = ctx->height;
    *j0 = (int)a;
    *j1 = (int)b;
    return a < b;
}

static int ascending(const void *a, const void *b) {
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

/* Buckets the triangles by the row blocks they overlap, in file order (a counting sort
 * into buffers reused across frames; the first pass keeps each triangle's block range in
 * bucket_range), then orders the blocks longest bucket first. */
int sb_bucket_triangles(sb_soft *ctx) {
    size_t blocks = (size_t)(ctx->height + SB_ROW_BLOCK - 1) / SB_ROW_BLOCK;
    if (sb_grow((void **)&ctx->bucket_start, &ctx->bucket_start_cap, blocks + 2, sizeof(uint32_t)) ||
        sb_grow((void **)&ctx->bucket_range, &ctx->bucket_range_cap, ctx->tri_count + 1, sizeof(uint32_t)))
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
    if (total > UINT32_MAX || sb_grow((void **)&ctx->bucket_tris, &ctx->bucket_cap, total + 1, sizeof(uint32_t)))
        return -1;
    for (size_t b = 2; b < blocks + 2; ++b) start[b] += start[b - 1];
    /* start[b + 1] is now where block b's list begins; fill it, moving it to its end */
    uint32_t *out = ctx->bucket_tris;
    for (size_t i = 0; i < ctx->tri_count; ++i) {
        uint32_t b0 = range[i] >> 16, nb = range[i] & 0xFFFFu;
        for (uint32_t b = b0; b < b0 + nb; ++b) out[start[b + 1]++] = (uint32_t)i;
    }
    /* The schedule: keys (UINT32_MAX - bucket length, block) ascending are the blocks
     * longest first, equal ones top first. */
    if (sb_grow((void **)&ctx->block_order, &ctx->block_order_cap, blocks, sizeof(uint32_t)) ||
        sb_grow((void **)&ctx->block_key, &ctx->block_key_cap, blocks, sizeof(uint64_t)))
        return -1;
    uint64_t *key = ctx->block_key;
    for (size_t b = 0; b < blocks; ++b) key[b] = (uint64_t)(UINT32_MAX - (start[b + 1] - start[b])) << 32 | b;
    qsort(key, blocks, sizeof *key, ascending);
    for (size_t b = 0; b < blocks; ++b) ctx->block_order[b] = (uint32_t)key[b];
    return 0;
}
