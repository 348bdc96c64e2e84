#version 450
// gouraud (SPEC §3): the rasterizer interpolates the vertex shades (noperspective).
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#ifdef SB_NORMALS
#include "fallback.glsl"
#endif

layout(location = 0) noperspective in float v_shade;
layout(location = 0) out vec4 out_shade; // shade, 0, 0, coverage
#ifdef SB_NORMALS
layout(location = 1) noperspective in vec3 v_normal;
layout(location = 1) out vec4 out_normal; // the normalized linear interpolation (SPEC §5)
#endif

void main() {
    out_shade = vec4(v_shade, 0.0, 0.0, 1.0);
#ifdef SB_NORMALS
    out_normal = vec4(phong_normal(v_normal), 0.0);
#endif
}
