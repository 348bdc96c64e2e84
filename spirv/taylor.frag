#version 450
// taylor (issue 13; Bishop and Weimer 1986): the triangle's two polynomials (taylor.geom)
// evaluated at the fragment's centre in window coordinates, then
//   ka + max(0, kd pl) + ks min(1, max(0, ph))^shininess     (pipelines/shading.h
// sb_taylor_shade). pl is not clamped above: the expansion's overshoot stays in the shade.
// The C path steps the same polynomials by forward differences along the row; a fragment
// sees no neighbour, so it evaluates directly (the C path's restarts do the same every
// 64 px), in double: where the normals nearly cancel (spreads of 173-180 degrees) the
// terms reach thousands while the value is near 1, and a float evaluation was off by up
// to 0.0187 (the 3,000-scene log, cases 377, 912, 2136, 2906; pipelines/vulkan/README.md).
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(location = 0) flat in vec4 g_o;
layout(location = 1) flat in dvec4 g_l0;
layout(location = 3) flat in dvec2 g_l1;
layout(location = 4) flat in dvec4 g_h0;
layout(location = 6) flat in dvec2 g_h1;
#ifdef SB_NORMALS
layout(location = 7) noperspective in vec3 g_normal;
#endif

layout(location = 0) out vec4 out_shade;
#ifdef SB_NORMALS
layout(location = 1) out vec4 out_normal;
#endif

// pipelines/shading.h sb_poly2_eval: T0 + u (T2 + T5 u + T4 v) + v (T1 + T3 v).
double poly(dvec4 t0, dvec2 t1, double u, double v) {
    return t0.x + u * (t0.z + t1.y * u + t1.x * v) + v * (t0.y + t0.w * v);
}

void main() {
    // Both exact in float: pixel centres and o are on the 1/256 grid (poly.glsl).
    vec2 p = image_xy();
    double u = double(p.x - g_o.x), v = double(p.y - g_o.y);
    float s = 0.0;
    if (HAS_KA) s += frame.material.x;
    if (HAS_KD) s += max(0.0, float(poly(g_l0, g_l1, u, v)));
    if (HAS_KS) {
        float ph = float(min(1.0lf, poly(g_h0, g_h1, u, v)));
        // pow(0, y) is undefined in GLSL; the limit is 0 for shininess > 0.
        s += ph > 0.0 ? frame.material.z * pow(ph, frame.material.w) : 0.0;
    }
    out_shade = vec4(g_o.z != 0.0 ? g_o.w : s, 1.0, 0.0, 1.0);
#ifdef SB_NORMALS
    // The normalized linear interpolation, as the C path writes it (span_poly.h).
    out_normal = vec4(g_normal * inversesqrt(max(dot(g_normal, g_normal), 1e-30)), 0.0);
#endif
}
