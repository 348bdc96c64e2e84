#version 450
// quadratic (issue 13): the 6-point quadratic in the Lagrange form, in the window
// triangle's barycentric coordinates b at the fragment's centre:
//   Q(b) = sum_k S_k b_k (2 b_k - 1) + 4 (S01 b0 b1 + S12 b1 b2 + S02 b0 b2),
// unclamped (SPEC §2's clamps act at the six nodes, where Q is Phong's shade). The Lagrange
// form rather than the C path's monomial one: the monomial coefficients grow as 1/area on
// slivers and cancel, and here they would be rounded to float first; b stays in [0, 1].
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(location = 0) flat in vec4 g_o;
layout(location = 1) flat in vec3 g_b;
layout(location = 2) flat in vec3 g_gx;
layout(location = 3) flat in vec3 g_gy;
layout(location = 4) flat in vec3 g_s;
layout(location = 5) flat in vec3 g_m;
#ifdef SB_NORMALS
layout(location = 6) noperspective in vec3 g_normal;
#endif

layout(location = 0) out vec4 out_shade;
#ifdef SB_NORMALS
layout(location = 1) out vec4 out_normal;
#endif

void main() {
    // Both exact in float: pixel centres and o are on the 1/256 grid (poly.glsl).
    vec2 p = image_xy();
    float u = p.x - g_o.x, v = p.y - g_o.y;
    vec3 b = g_b + g_gx * u + g_gy * v;
    float q = dot(g_s, b * (2.0 * b - 1.0)) + 4.0 * dot(g_m, vec3(b.x * b.y, b.y * b.z, b.x * b.z));
    out_shade = vec4(g_o.z != 0.0 ? g_o.w : q, 1.0, 0.0, 1.0);
#ifdef SB_NORMALS
    // The normalized linear interpolation, as the C path writes it (span_poly.h).
    out_normal = vec4(g_normal * inversesqrt(max(dot(g_normal, g_normal), 1e-30)), 0.0);
#endif
}
