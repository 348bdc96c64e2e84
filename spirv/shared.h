// spirv/shared.h: the layouts shared by the Vulkan backend (C++) and the shaders (GLSL).
//
// One definition of every push-constant block, uniform block, binding and
// specialization id, so the two sides cannot drift (STYLE.md §3). The GLSL side
// includes this file through GL_GOOGLE_include_directive.
#ifndef SB_SPIRV_SHARED_H
#define SB_SPIRV_SHARED_H

// Specialization constants: which lighting terms run (SPEC §2: a term whose
// coefficient is 0 is not computed).
#define SB_SPEC_HAS_KA 0
#define SB_SPEC_HAS_KD 1
#define SB_SPEC_HAS_KS 2
// (id 3 was the exact fallback's: it is a shader module of its own now, fallback.glsl)

// How positions reach the rasterizer (issue 17): true, the host transforms every vertex in
// double each frame and uploads window positions snapped to 1/256 px (w = 1), so that
// lavapipe's attribute planes are the soft path's; false, the vertex shader applies
// DrawPush.mvp in float to camera-relative object positions (the benchmarks' option B).
#define SB_SPEC_HOST_TRANSFORM 4
// Where the exact fallback finds a vertex in the storage buffers (floats per vertex and the
// normal's offset): the positions and normals are separate streams, or one interleaved.
#define SB_SPEC_POS_STRIDE 5
#define SB_SPEC_NRM_STRIDE 6
#define SB_SPEC_NRM_OFFSET 7
// Where the image's pixel (0, 0) sits in the framebuffer (vk_pipeline.hpp, fb_origin()):
// gl_FragCoord minus this is the image (window) position of SPEC §1.
#define SB_SPEC_FB_ORIGIN_X 8
#define SB_SPEC_FB_ORIGIN_Y 9

// Descriptor set 0.
#define SB_BINDING_FRAME 0     // uniform SbFrame
#define SB_BINDING_INDICES 1   // storage uint[]: the index list, for rare fallbacks
#define SB_BINDING_POSITIONS 2 // storage float[]: the position stream (vec4 per vertex)
#define SB_BINDING_NORMALS 3   // storage float[]: the normal stream (object space)
#define SB_BINDING_CLIPPED 4   // storage uint[]: per triangle, 1 where lavapipe clips it at the
                               // viewport's sides (its attributes there are unreliable)

// Vertex layout (vertex input locations): location 0 the position, vec4 (with the host
// transform: Vulkan clip coordinates, w = 1 for snapped window positions; otherwise the
// object position minus the mesh's origin, w = 1); location 1 the object-space normal, vec3.
#define SB_POSITION_FLOATS 4
#define SB_NORMAL_FLOATS 3

// EA: a slerp whose angle exceeds this uses the nearest endpoint (project rule, SPEC §3,
// the same on the soft path): slerp(a, b, t) = t < 0.5 ? a : b.
#define SB_EA_OPPOSITE_THETA (3.14159265358979 - 1e-3)
// The shaders' lerp threshold: below this angle a slerp is evaluated as the lerp
// (1-t)a + tb (SPEC §3), within theta^2/8 = 1.3e-11 of it there. Above it the rotation form
// of common.glsl, cos(t theta) a + sin(t theta) e, divides by nothing that vanishes and
// turns an absolute error of the driver's sin and cos (all Vulkan bounds) into an absolute
// error of the normal of the same size, so it needs no larger threshold. (The quotient form
// it replaced, sin((1-t) theta)/sin theta, needed 1e-2, whose lerp is 1.3e-5 short: with a
// specular of shininess 1000 that is 1.2 % of ks at the highlight.) It stays above the
// float32 span kernel's 1e-6, so that where a more precise path lerps, this one does too.
#define SB_LERP_THETA_GLSL 1e-5
// Phong: an interpolated normal shorter than this uses the normal of the vertex with the
// largest barycentric weight (project rule, SPEC §3).
#define SB_PHONG_MIN_LENGTH 1e-6

#ifdef __cplusplus
#include <cstdint>
namespace sb::vk::gpu {
// Per draw (one mesh): push constants, std430 layout.
struct DrawPush {
    float mvp[16];         // without the host transform: (object - origin) -> Vulkan clip
    float normal[12];      // mat3 object -> eye normals (inverse transpose, scaled so that its
                           // largest entry is 1: normalized anyway), 3 columns of vec4
    int32_t first_index;   // the draw's firstIndex, for gl_PrimitiveID lookups
    int32_t vertex_offset; // the draw's vertexOffset
};
static_assert(sizeof(DrawPush) == 120, "DrawPush must match the GLSL block");
// Per frame: uniform block, std140 layout.
struct Frame {
    float light[4];    // L, eye space, unit
    float half_vec[4]; // H = normalize(L + V), eye space
    float material[4]; // ka, kd, ks, shininess
    float viewport[4]; // sx, sy, tx, ty: window = ndc * s + t (the VkViewport's, vk_pipeline.cpp)
};
static_assert(sizeof(Frame) == 64, "Frame must match the GLSL block");
} // namespace sb::vk::gpu
#else
layout(push_constant, std430) uniform DrawPush {
    mat4 mvp;
    mat3 normal;
    int first_index;
    int vertex_offset;
} draw;

layout(set = 0, binding = SB_BINDING_FRAME, std140) uniform Frame {
    vec4 light;
    vec4 half_vec;
    vec4 material;
    vec4 viewport;
} frame;

layout(constant_id = SB_SPEC_HAS_KA) const bool HAS_KA = false;
layout(constant_id = SB_SPEC_HAS_KD) const bool HAS_KD = true;
layout(constant_id = SB_SPEC_HAS_KS) const bool HAS_KS = false;
layout(constant_id = SB_SPEC_HOST_TRANSFORM) const bool HOST_TRANSFORM = true;
layout(constant_id = SB_SPEC_POS_STRIDE) const int POS_STRIDE = SB_POSITION_FLOATS;
layout(constant_id = SB_SPEC_NRM_STRIDE) const int NRM_STRIDE = SB_NORMAL_FLOATS;
layout(constant_id = SB_SPEC_NRM_OFFSET) const int NRM_OFFSET = 0;
layout(constant_id = SB_SPEC_FB_ORIGIN_X) const int FB_ORIGIN_X = 0;
layout(constant_id = SB_SPEC_FB_ORIGIN_Y) const int FB_ORIGIN_Y = 0;
#endif

#endif
