#version 450
// phong (SPEC §3): normals interpolated linearly in window space, normalized, shaded.
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"
#include "fallback.glsl"

layout(location = 0) noperspective in vec3 v_normal;
layout(location = 0) out vec4 out_shade;
#ifdef SB_NORMALS
layout(location = 1) out vec4 out_normal;
#endif

void main() {
    vec3 n = phong_normal(v_normal);
    out_shade = vec4(shade(n), 0.0, 0.0, 1.0);
#ifdef SB_NORMALS
    out_normal = vec4(n, 0.0);
#endif
}
