// spirv/fallback.glsl: recomputing a fragment's interpolation from its triangle, for the
// rare fragments where the rasterizer's interpolated attributes cannot be used.
//
// - The Phong project rule of SPEC §3: where the linearly interpolated normal is shorter
//   than 1e-6 (near-opposite vertex normals), use the normal of the vertex with the
//   largest barycentric weight. Without VK_KHR_fragment_shader_barycentric (lavapipe has
//   none) the weights are recomputed here: gl_PrimitiveID indexes the index and vertex
//   buffers, bound as storage buffers.
// - Mesa 22.3's clipper (draw_pipe_clip.c, interp()) computes the noperspective weight of
//   a vertex it creates as (dst - out) / (in - out) in NDC x, whenever the two x differ at
//   all. When a triangle is clipped by two viewport planes, the second clip edge lies on
//   the first plane, both ends have the same NDC x up to rounding, and the weight is 0/0
//   (NaN attributes) or rounding over rounding (finite and wrong: 2.5e-3 on the whole image
//   of the hard case extreme-large with a 16384-px viewport, none with 2048 or 4096 px).
//   The viewport reaches far beyond the image (vk_pipeline.cpp), so this needs a triangle
//   reaching thousands of pixels out; the host flags each such triangle (SB_BINDING_CLIPPED)
//   and its fragments are interpolated here instead.
//
// The exact path is compiled in only with SB_EXACT_FALLBACK (a shader module of its own,
// spirv/CMakeLists.txt), which the host picks only where it can fire (vk_scene.cpp): for
// the Phong rule, a triangle whose normals' convex hull passes within 1e-3 of the origin;
// for the clipper, a triangle that reaches beyond the viewport. Elsewhere the replacement
// values below are unreachable. It is a module, not a specialization constant, because
//   - lavapipe executes both sides of a branch under a mask, so the exact path's mere
//     presence costs every fragment, and
//   - a fragment shader that declares gl_PrimitiveID, even in code a specialization
//     constant removes, makes Mesa's draw module run every triangle through its primitive
//     assembler (draw_prim_assembler.c: a realloc and a vertex copy per triangle; the
//     bunny's gouraud frame at 256^2: 111.5 M instructions with the declaration, 60.2 M
//     without, callgrind).
#ifdef SB_EXACT_FALLBACK
layout(set = 0, binding = SB_BINDING_INDICES, std430) readonly buffer Indices { uint indices[]; };
layout(set = 0, binding = SB_BINDING_POSITIONS, std430) readonly buffer Positions { float positions[]; };
layout(set = 0, binding = SB_BINDING_NORMALS, std430) readonly buffer Normals { float normals[]; };
layout(set = 0, binding = SB_BINDING_CLIPPED, std430) readonly buffer Clipped { uint clipped[]; };

// True where lavapipe clipped this fragment's triangle at the viewport's sides.
bool clipped_at_viewport() { return clipped[draw.first_index / 3 + gl_PrimitiveID] != 0u; }

struct TriangleAt {
    vec3 weight; // barycentric weights of the fragment centre, summing to 1
    vec3 n[3];   // unit eye-space vertex normals
};

TriangleAt triangle_at_fragment() {
    vec2 p = image_xy();
    vec2 win[3];
    TriangleAt t;
    for (int k = 0; k < 3; ++k) {
        uint v = indices[draw.first_index + 3 * gl_PrimitiveID + k] + uint(draw.vertex_offset);
        uint o = v * uint(POS_STRIDE), on = v * uint(NRM_STRIDE) + uint(NRM_OFFSET);
        vec4 clip = clip_position(vec4(positions[o], positions[o + 1], positions[o + 2], positions[o + 3]));
        // The viewport mapping of the rasterizer (upright, SPEC §1). A vertex behind the
        // eye (w <= 0, near-plane clipped) gives a meaningless point; the weights are then
        // clamped below, so the result stays finite and in range.
        win[k] = window_xy(clip, abs(clip.w) > 1e-30 ? clip.w : 1e-30);
        t.n[k] = eye_normal(vec3(normals[on], normals[on + 1], normals[on + 2]));
    }
    // Signed sub-areas opposite each vertex.
    vec3 a = vec3((win[1].x - p.x) * (win[2].y - p.y) - (win[2].x - p.x) * (win[1].y - p.y),
                  (win[2].x - p.x) * (win[0].y - p.y) - (win[0].x - p.x) * (win[2].y - p.y),
                  (win[0].x - p.x) * (win[1].y - p.y) - (win[1].x - p.x) * (win[0].y - p.y));
    float area = a.x + a.y + a.z;
    a = area != 0.0 ? max(a / area, vec3(0.0)) : vec3(1.0, 0.0, 0.0);
    float sum = a.x + a.y + a.z;
    t.weight = sum > 0.0 && !isnan(sum) ? a / sum : vec3(1.0, 0.0, 0.0);
    return t;
}

vec3 largest_weight_normal(TriangleAt t) {
    if (t.weight.x >= t.weight.y && t.weight.x >= t.weight.z) return t.n[0];
    return t.weight.y >= t.weight.z ? t.n[1] : t.n[2];
}

// Phong's normal from the triangle (SPEC §3 with the project rule).
vec3 phong_normal_exact() {
    TriangleAt t = triangle_at_fragment();
    vec3 n = t.weight.x * t.n[0] + t.weight.y * t.n[1] + t.weight.z * t.n[2];
    float len = length(n);
    return len >= SB_PHONG_MIN_LENGTH ? n / len : largest_weight_normal(t);
}

// The rasterizer's normal, normalized, unless it is unusable (short, NaN, or from a
// triangle the clipper cut at the viewport).
vec3 phong_normal(vec3 n) {
    float len = length(n);
    bool usable = len >= SB_PHONG_MIN_LENGTH; // NaN fails the test
    return usable && !clipped_at_viewport() ? n / len : phong_normal_exact();
}
#else
// Without the exact path the host has proven |n| >= 1e-3 on every triangle and that no
// triangle reaches beyond the viewport, so the replacement is unreachable: the view
// direction, unit and finite.
vec3 phong_normal(vec3 n) {
    float len = length(n);
    return len >= SB_PHONG_MIN_LENGTH ? n / len : vec3(0.0, 0.0, 1.0); // NaN fails the test
}
#endif
