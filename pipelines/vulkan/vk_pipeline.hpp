// pipelines/vulkan/vk_pipeline.hpp: the descriptor set, the pipeline layout and one
// graphics pipeline per interpolant (internal to the backend).
#pragma once

#include <vulkan/vulkan.h>

#include "vk_backend.hpp"
#include "vk_scene.hpp"

namespace sb::vk {

// Every stage a pipeline may have: the set and the push constants are visible to all.
constexpr VkShaderStageFlags kShaderStages =
    VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_GEOMETRY_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;

// The viewport, centred on the image: per axis the largest power of two the device allows
// (16384 on lavapipe), at least the image (else the image itself); with guard_band false,
// the image. A power-of-two scale makes the host's snapped window positions exact
// (vk_scene.cpp), and the guard band keeps lavapipe from clipping at the image border.
// The image at the framebuffer's origin (ox = oy = 0); place_image() may move it.
Viewport make_viewport(const VkPhysicalDeviceLimits &l, int width, int height, bool guard_band);
// The viewport of a pw x ph span centred on a width x height image: make_viewport()'s
// mapping, for any span (the host transform's tests use scales that are not powers of two).
Viewport viewport_of_span(int width, int height, double pw, double ph);

// The far-corner margin (issue 17; pipelines/vulkan/README.md, "Triangles that reach far
// past the framebuffer's origin"). Mesa 22.3's llvmpipe bins a triangle whose bounding box,
// clamped at the framebuffer's origin, lies inside one 64-px tile to its single-tile
// rasterizers, which hold every edge of the whole box in 32 bits. A triangle that reaches
// about 2,900 px to the left of or above the origin with only a corner in the first tile
// overflows there and draws nothing. With the image one tile in from the framebuffer's
// top-left corner, such a triangle spans two tiles and takes the 64-bit binning path, which
// keeps only the edges that cross each tile.
//
// The margin costs accuracy elsewhere: llvmpipe evaluates attributes from their value at the
// framebuffer's origin, 64 px further away, so a tiny or sliver triangle's steep planes
// round worse (the 3,000 triangles' worst shade 2.8e-4 -> 9.5e-4, still within SPEC's
// 2e-3). So the renderer places the image in by the margin only when the scene has a
// triangle that could trip the fault (SceneGeometry::far_corner), or when asked.
// The margin the device's limits leave room for: kFbOriginTile, or 0 (in both axes).
int fb_origin(const VkPhysicalDeviceLimits &l, int width, int height);
// Moves the image to (origin, origin) in the framebuffer: the VkViewport's x, y and ox, oy
// (the scissor, the render area, the readback and the shaders' FB_ORIGIN follow ox, oy).
void place_image(Viewport &v, int origin);

struct PipelineObjects {
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
    VkDescriptorPool descriptor_pool = VK_NULL_HANDLE;
    VkDescriptorSet set = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE; // set 0 and the DrawPush range, every stage
    VkPipeline pso = VK_NULL_HANDLE;
};

// The set of spirv/shared.h: the frame UBO and the index list and vertex streams as SSBOs
// (for the exact fallback of spirv/fallback.glsl), and the layout with the push constants.
void create_layout(VkDevice d, PipelineObjects &p, VkBuffer frame, VkBuffer indices, VkBuffer positions,
                   VkBuffer normals, VkBuffer clipped);

struct PipelineDesc {
    Pipeline pipeline = Pipeline::bare;
    bool normals = false;      // a second colour target (the -DSB_NORMALS=1 shaders)
    int width = 0, height = 0; // the image: the scissor
    Viewport viewport;         // make_viewport()
    sb_cull cull = SB_CULL_BACK;
    bool interleaved = false; // Variant::interleaved: one vertex stream
    // Specialization constants (spirv/shared.h): the lighting terms that run (SPEC §2) and
    // whether the host transforms; and the fragment shader with the exact fallback or not.
    bool has_ka = false, has_kd = true, has_ks = false, exact_fallback = false;
    bool host_transform = true;
    bool primid_route = false; // Variant::primid_route (taylor only, benchmark only)
};

// Needs create_layout() first; render_pass is that of the targets (vk_resources.hpp).
void create_pipeline(VkDevice d, PipelineObjects &p, const PipelineDesc &desc, VkRenderPass render_pass);
void destroy_pipeline_objects(VkDevice d, PipelineObjects &p);

} // namespace sb::vk
