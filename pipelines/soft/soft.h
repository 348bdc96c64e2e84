/* pipelines/soft/soft.h: the C software pipeline (SPEC §1-§3). C11, no Vulkan.
 *
 * One context owns every buffer; a frame of the same size reuses them, so the
 * timed loop allocates nothing. The context is not thread-safe; it runs its own
 * worker threads (sb_soft_set_threads).
 */
#ifndef SB_SOFT_H
#define SB_SOFT_H

#include <stddef.h>
#include <stdint.h>

#include "../scene.h"
#include "../shading.h" /* sb_shade_ref, sb_slerp_ref, sb_angle_ref: the double references */

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sb_soft sb_soft;

/* Flags for sb_soft_render. */
enum {
    SB_SOFT_NORMALS = 1u << 0, /* also write the interpolated unit normal per pixel */
    SB_SOFT_SKIP = 1u << 1,    /* also write the SB_SKIP_* mask per pixel */
    SB_SOFT_BARE = 1u << 2     /* benchmark baseline: depth test and write of a constant
                                  shade 1, no interpolant (the fill-rate limit, issue 8) */
};

/* Bits of the skip mask: pixels that comparisons skip (SPEC §1, §3). */
enum {
    SB_SKIP_DEPTH_TIE = 1u << 0,     /* the winner has a competitor within 1e-4 in depth */
    SB_SKIP_NEAR_OPPOSITE = 1u << 1, /* a slerp has theta > pi - 2e-3 (ea), or the phong
                                        lerp is shorter than 1e-3 */
    SB_SKIP_CLIPPED = 1u << 2        /* drawn by a triangle clipped at the near plane */
};

typedef enum sb_status {
    SB_OK = 0,
    SB_ERR_NOMEM = 1,
    SB_ERR_SIZE = 2, /* width or height out of range */
    SB_ERR_SCENE = 3 /* singular model-view or similar */
} sb_status;

typedef struct sb_soft_frame {
    int width, height;
    const float *shade;     /* W*H, unclamped; 0 where uncovered */
    const uint8_t *covered; /* W*H, 1 or 0 */
    const float *depth;     /* W*H, window z; 1.0 where uncovered */
    const float *normals;   /* 3*W*H with SB_SOFT_NORMALS, else NULL */
    const uint8_t *skip;    /* W*H with SB_SOFT_SKIP, else NULL */
    size_t triangles_in;    /* triangles submitted */
    size_t triangles_drawn; /* after culling, clipping and zero-area removal */
} sb_soft_frame;

sb_soft *sb_soft_create(void);
void sb_soft_destroy(sb_soft *ctx);
/* Caps the worker threads (>= 1); 0 means all cores. */
void sb_soft_set_threads(sb_soft *ctx, int threads);
int sb_soft_threads(const sb_soft *ctx);

/* Renders one frame (transform, clip, raster, shade) into the context's buffers. */
sb_status sb_soft_render(sb_soft *ctx, const sb_scene *scene, sb_interp interp, int width, int height, unsigned flags);
/* Resolves coverage (and zeroes uncovered pixels) of the last frame; outside the timed
 * region. The pointers stay valid until the next render or destroy. */
void sb_soft_get_frame(sb_soft *ctx, sb_soft_frame *out);

/* The SIMD level the span loops run at: "avx2" (AVX2 + FMA, found by CPU detection) or
 * "scalar" (the portable build of the same kernels; forced by the environment variable
 * SB_SIMD=scalar). Fixed at the first call. */
const char *sb_soft_simd_level(void);

/* Statistics of the last frame, for benchmarks: the spans (triangle rows with at least
 * one pixel) and their pixels before the depth test. */
void sb_soft_last_spans(const sb_soft *ctx, size_t *spans, size_t *span_pixels);

/* Test hook (tests/hard, and sb_soft_ea_probe below): runs the shipped EA span kernel (the float32
 * recurrence, exactly as sb_soft_render runs it) on one span from (xl, nl) to (xr, nr),
 * for the pixels i0 <= i < i1 (centres i + 1/2), with the scene's lighting. Writes
 * shade[i] (and normals[3i..3i+2] unless NULL); depth[i0..i1) is scratch. */
void sb_soft_ea_span(const sb_scene *scene, const float nl[3], const float nr[3], double xl, double xr, int i0, int i1,
                     float *shade, float *normals, float *depth);

/* Test hook (tests/soft/test_clip.cpp): clips one triangle, given in clip coordinates
 * (x, y, z, w; window coordinates with w = 1 for the screen camera) with unit normals, as
 * the geometry stage does at width x height: against the near plane (z >= -w) and the
 * guard band (|x|, |y| <= 2^20 px) where a vertex lies outside them. Writes the polygon
 * left (at most 9 vertices, in double, before the divide) and returns its vertex count. */
int sb_soft_clip_probe(const sb_scene *scene, int width, int height, const double p[3][4], const double n[3][3],
                       double out_p[9][4], double out_n[9][3]);

/* Test hook for the stability table (bench/stability_table.cpp, SPEC §3, issue 6): one EA
 * method of the C path on a span of n >= 2 pixels (centres i + 1/2, s = (i + 1/2)/n) from
 * a to b, with the scene's lighting; writes shade[i] and normals[3i..3i+2] in double.
 * Returns the method's restart spacing in pixels (0: none), or -1 on bad input. */
typedef enum sb_soft_ea_probe_kind {
    SB_EA_PROBE_EXACT,        /* SPEC §3 per pixel in double (sb_slerp_ref, sb_shade_ref) */
    SB_EA_PROBE_KERNEL_F32,   /* the span kernel, float32, as sb_soft_render runs it */
    SB_EA_PROBE_EDGE_F64,     /* the edge recurrence, double, as the rasterizer runs it
                                 (Reinsch's form, anchors every 64 rows), over n rows */
    SB_EA_PROBE_TWO_TERM_F32, /* the plain two-term recurrence, no restarts (SPEC §3's
                                 counter-example; it renders nothing) */
    SB_EA_PROBE_TWO_TERM_F64
} sb_soft_ea_probe_kind;
int sb_soft_ea_probe(const sb_scene *scene, sb_soft_ea_probe_kind kind, const float a[3], const float b[3], int n,
                     double *shade, double *normals);

/* Test hook (tests/soft/test_simd.cpp): with enabled 0, the rasterizer sets every EA edge
 * up for each triangle and row block, without its per-thread edge cache (raster.c), which
 * shares an edge between the two triangles that have it. The image must not change. */
void sb_soft_set_ea_cache(sb_soft *ctx, int enabled);
/* For tests: phong's packed path for small, well-conditioned triangles (sb_phong_tri in
 * span.h) on (the default) or off, so that every triangle takes the span path. */
void sb_soft_set_phong_pack(sb_soft *ctx, int enabled);

/* For the stability table (issue 13): how often taylor's and quadratic's span kernels
 * restart their forward differences from the polynomial, in pixels (span.h). */
int sb_soft_poly_restart_px(void);

#ifdef __cplusplus
}
#endif
#endif
