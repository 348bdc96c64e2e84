#version 450
// gouraud (SPEC §3): the rasterizer interpolates the vertex shades (noperspective).
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "fallback.glsl"

layout(location = 0) noperspective in float v_shade;
layout(location = 0) out vec4 out_shade; // shade, 0, 0, coverage
#ifdef SB_NORMALS
layout(location = 1) noperspective in vec3 v_normal;
layout(location = 1) out vec4 out_normal; // the normalized linear interpolation (SPEC §5)
#endif

// The vertex shades interpolated from the triangle: only where the rasterizer's value is
// NaN (see fallback.glsl: Mesa's clipper at image corners); 0 without EXACT_FALLBACK.
float gouraud_exact() {
    TriangleAt t = triangle_at_fragment();
    return t.weight.x * shade(t.n[0]) + t.weight.y * shade(t.n[1]) + t.weight.z * shade(t.n[2]);
}

void main() {
    out_shade = vec4(isnan(v_shade) ? (EXACT_FALLBACK ? gouraud_exact() : 0.0) : v_shade, 0.0, 0.0, 1.0);
#ifdef SB_NORMALS
    out_normal = vec4(phong_normal(v_normal), 0.0);
#endif
}
