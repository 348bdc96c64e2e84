#version 450
// Benchmark only (issue 13: "measure the geometry-shader route against the gl_PrimitiveID
// route"; vk_costbench --primid-route, Variant::primid_route): taylor's fragment work on the
// gl_PrimitiveID route, with no geometry shader: the fragment reads its triangle's 16 floats
// (expansion point, flag, constant, the two polynomials) from a storage buffer at
// gl_PrimitiveID and evaluates them as taylor.frag does. Whatever fills that buffer (the host
// or a compute pass, each frame) is not here: this is the route's per-fragment cost, a lower
// bound of its frame. It reads the position stream as the buffer (its values are not
// coefficients: the instruction count is what is measured, and no branch depends on them).
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(set = 0, binding = SB_BINDING_POSITIONS, std430) readonly buffer Coeffs { float coeffs[]; };
layout(location = 0) out vec4 out_shade;

float poly(vec4 t0, vec2 t1, float u, float v) {
    return t0.x + u * (t0.z + t1.y * u + t1.x * v) + v * (t0.y + t0.w * v);
}

void main() {
    uint n = uint(coeffs.length());
    uint mask = (1u << uint(findMSB(n))) - 1u; // stay inside the buffer, whatever its size
    uint base = uint(draw.first_index / 3 + gl_PrimitiveID) * 16u;
    float c[16];
    for (uint k = 0u; k < 16u; ++k) c[k] = coeffs[(base + k) & mask];
    vec4 o = vec4(c[0], c[1], c[2], c[3]);
    vec4 l0 = vec4(c[4], c[5], c[6], c[7]), h0 = vec4(c[10], c[11], c[12], c[13]);
    vec2 l1 = vec2(c[8], c[9]), h1 = vec2(c[14], c[15]);
    vec2 p = image_xy();
    float u = p.x - o.x, v = p.y - o.y;
    float s = 0.0;
    if (HAS_KA) s += frame.material.x;
    if (HAS_KD) s += max(0.0, poly(l0, l1, u, v));
    if (HAS_KS) {
        float ph = min(1.0, poly(h0, h1, u, v));
        s += ph > 0.0 ? frame.material.z * pow(ph, frame.material.w) : 0.0;
    }
    out_shade = vec4(o.z != 0.0 ? o.w : s, 1.0, 0.0, 1.0);
}
