#version 450
// ea (SPEC §3, the seed's steps (1)-(8) and its eq. 4): the equal-angle scanline function,
// evaluated directly per fragment. (The C path uses the Barrera et al. recurrence along
// spans, which a fragment shader cannot: fragments do not see their neighbours.)
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(location = 0) noperspective in vec3 g_normal;
layout(location = 1) flat in vec4 g_x;
layout(location = 2) flat in vec3 g_y;
layout(location = 3) flat in vec3 g_n0;
layout(location = 4) flat in vec3 g_n1;
layout(location = 5) flat in vec3 g_n2;
layout(location = 6) flat in vec3 g_theta;
layout(location = 7) flat in vec3 g_e01;
layout(location = 8) flat in vec3 g_e12;
layout(location = 9) flat in vec3 g_e02;

layout(location = 0) out vec4 out_shade;
#ifdef SB_NORMALS
layout(location = 1) out vec4 out_normal;
#endif

// (v - a) / (b - a) on [0, 1]; clamped because the rasterizer may cover a pixel whose
// centre the snapped triangle just misses, and guarded against a horizontal edge.
float param(float v, float a, float b) {
    float d = b - a;
    return d != 0.0 ? clamp((v - a) / d, 0.0, 1.0) : 0.0;
}

// Written with selects rather than branches: lavapipe runs both sides of a branch under a
// mask, so a branchy version pays for two short-edge slerps and two span slerps.
vec3 ea_normal(vec2 p) {
    // The long edge V0 -> V2.
    float tl = param(p.y, g_y.x, g_y.z);
    float xl = mix(g_x.x, g_x.z, tl);
    vec3 nl = slerp_axis_theta(g_n0, g_n2, g_e02, tl, g_theta.z);
    // The short edge: V0 -> V1 above y1, V1 -> V2 from y1 on.
    bool upper = p.y < g_y.y;
    float ya = upper ? g_y.x : g_y.y, yb = upper ? g_y.y : g_y.z;
    float xa = upper ? g_x.x : g_x.y, xb = upper ? g_x.y : g_x.z;
    vec3 na = upper ? g_n0 : g_n1, nb = upper ? g_n1 : g_n2;
    float t = param(p.y, ya, yb);
    float xs = mix(xa, xb, t);
    vec3 ns = slerp_axis_theta(na, nb, upper ? g_e01 : g_e12, t, upper ? g_theta.x : g_theta.y);
    // Left and right by x, then the span slerp.
    bool short_left = xs < xl;
    vec3 n_left = short_left ? ns : nl, n_right = short_left ? nl : ns;
    float s = param(p.x, short_left ? xs : xl, short_left ? xl : xs);
    return slerp(n_left, n_right, s);
}

void main() {
    vec3 n;
    if (g_x.w != 0.0) {
        // Near-plane clipped: the geometry shader saw the unclipped triangle, but the
        // fragments belong to the fan triangles of the clipped polygon, whose vertices it
        // cannot see. SPEC §1 asks only for agreeing coverage and finite, in-range shades
        // there, so use the normalized linear interpolation (Phong). The fallback for a
        // vanishing length is the normal of the sorted top vertex: unit and finite.
        float len = length(g_normal);
        n = len >= SB_PHONG_MIN_LENGTH ? g_normal / len : g_n0;
    } else {
        n = ea_normal(image_xy());
    }
    out_shade = vec4(shade(n), 1.0, 0.0, 1.0);
#ifdef SB_NORMALS
    out_normal = vec4(n, 0.0);
#endif
}
