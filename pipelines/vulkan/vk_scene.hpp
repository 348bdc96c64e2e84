// pipelines/vulkan/vk_scene.hpp: the scene as the GPU reads it (internal to the backend).
//
// Host code only, no Vulkan calls: the viewport's mapping, the per-mesh matrices (SPEC §1),
// the index list and the vertex streams, the host transform that fills the position stream
// every frame (issue 17), the host's checks that decide whether the exact fallback of
// spirv/fallback.glsl is needed, and the frame's uniform block.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "../scene.h"
#include "shared.h"

namespace sb::vk {

// The VkViewport and the mapping it makes: window = ndc * s + t, centred on the image
// (t = W/2, H/2; sy < 0 for the upright image, SPEC §1). [x0, x1] x [y0, y1] is the window
// rectangle it covers: beyond it lavapipe clips.
constexpr int kFbOriginTile = 64; // llvmpipe's tile: the far-corner margin (vk_pipeline.hpp)

struct Viewport {
    float x = 0, y = 0, width = 0, height = 0;
    double sx = 1, sy = -1, tx = 0, ty = 0;
    double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
    int ox = 0, oy = 0; // fb_origin(): the image's pixel (0, 0) in the framebuffer
};

struct DrawCall {
    gpu::DrawPush push{};
    uint32_t first_index = 0, index_count = 0;
};

// One mesh's transform: object -> eye (mv) and eye -> GL clip (proj), the soft path's two
// stages in double; screen cameras have mv only (positions are window pixels).
struct MeshTransform {
    double mv[16], proj[16];
    size_t first = 0, count = 0;  // its vertices in the scene's numbering
    double origin[3] = {0, 0, 0}; // option B: the object-space centre subtracted before float
};

// Everything the frame needs from the scene, made once per Renderer.
struct SceneGeometry {
    const sb_scene *scene = nullptr;
    int width = 0, height = 0;
    Viewport vp;
    bool host_transform = true;
    bool screen = false;
    std::vector<MeshTransform> meshes;
    size_t scene_vertices = 0;
    // The streams: the scene's vertices, then a clip-form copy of each vertex that a
    // window-form triangle and a clip-form triangle share (see vk_scene.cpp).
    size_t stream_vertices = 0;
    std::vector<uint8_t> window_form; // per scene vertex
    std::vector<uint32_t> copy_slot;  // per scene vertex: its clip-form copy, or UINT32_MAX
    std::vector<uint32_t> indices;    // in file order, stream numbering (vertex_offset 0)
    std::vector<DrawCall> draws;      // one per mesh with triangles, in file order
    size_t triangles = 0;
    size_t clip_form_triangles = 0;
    // The host's checks for spirv/fallback.glsl:
    bool phong_rule = false;       // a triangle's eye normals have a convex hull within 1e-3 of 0
    bool beyond_viewport = false;  // a triangle reaches beyond the viewport (lavapipe clips it)
    std::vector<uint32_t> clipped; // per triangle in file order: 1 where it does (SB_BINDING_CLIPPED)
    // A triangle that could trip llvmpipe's single-tile overflow with the image at the
    // framebuffer's origin (vk_pipeline.hpp, place_image()): its window box reaches left of
    // or above the image, stays inside the first 64-px tile, and spans at least
    // kFarCornerReach px corner to corner; or any triangle lavapipe clips itself (its new
    // vertices are not known here).
    bool far_corner = false;
};

// The far-corner test's reach: the overflow needs an edge constant of 2^39 in llvmpipe's
// 1/256-px units, (edge length x distance) >= 2^23 px^2, which a box of diagonal d bounds
// by d^2: no triangle with d < 2896 px can trip it. 2048 leaves a factor 2.
constexpr double kFarCornerReach = 2048.0;

// Throws Failure(2) for a mesh with a singular model-view matrix or beyond 32-bit indices.
SceneGeometry build_geometry(const sb_scene &scene, int width, int height, const Viewport &vp, bool host_transform);

// The position stream (SB_POSITION_FLOATS per vertex, `stride` floats apart). With the host
// transform this is the frame's transform, run every frame; otherwise it is written once.
void write_positions(const SceneGeometry &g, float *dst, size_t stride);
// The normal stream (object-space normals, SB_NORMAL_FLOATS each, `stride` floats apart).
void write_normals(const SceneGeometry &g, float *dst, size_t stride);

// The frame's uniform block: light, half vector, material, the viewport mapping.
gpu::Frame frame_block(const sb_scene &scene, const Viewport &vp);

} // namespace sb::vk
