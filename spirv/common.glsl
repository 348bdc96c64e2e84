// spirv/common.glsl: the vertex transforms (SPEC §1), lighting (SPEC §2), slerp (SPEC §3)
// and the project's fallback rules, shared by the interpolants' shaders.
#include "shared.h"

// SPEC §1: the eye-space unit normal, by the inverse transpose of the model-view matrix.
vec3 eye_normal(vec3 n_object) { return normalize(draw.normal * n_object); }

// The clip position of a vertex (SPEC §1). With the host transform the vertex stream holds
// it already (Vulkan clip coordinates; w = 1 and window positions snapped to 1/256 px for
// every triangle that needs no clipping: vk_scene.cpp); otherwise DrawPush.mvp maps the
// camera-relative object position in float.
vec4 clip_position(vec4 p) { return HOST_TRANSFORM ? p : draw.mvp * vec4(p.xyz, 1.0); }

// The rasterizer's viewport mapping, upright (SPEC §1): window = ndc * s + t, s and t those
// of the VkViewport (vk_pipeline.cpp; sy < 0). s is a power of two where the device allows,
// so with w = 1 this returns the host's snapped window position exactly. w: the clip w,
// guarded by the caller.
vec2 window_xy(vec4 clip, float w) { return (clip.xy / w) * frame.viewport.xy + frame.viewport.zw; }

// The fragment's pixel centre in window (image) coordinates, those of window_xy(): the
// image sits at (FB_ORIGIN_X, FB_ORIGIN_Y) in the framebuffer (vk_pipeline.hpp,
// fb_origin()). Exact in float: both terms are on the 1/2-px grid and below 2^16. A macro:
// gl_FragCoord exists in fragment shaders only, and every stage includes this file.
#define image_xy() (gl_FragCoord.xy - vec2(FB_ORIGIN_X, FB_ORIGIN_Y))

// SPEC §2: shade(N) = ka + kd max(0, N.L) + ks max(0, N.H)^shininess. The terms are
// specialised away when their coefficient is 0.
float shade(vec3 n) {
    float s = 0.0;
    if (HAS_KA) s += frame.material.x;
    if (HAS_KD) s += frame.material.y * max(0.0, dot(n, frame.light.xyz));
    if (HAS_KS) {
        float d = dot(n, frame.half_vec.xyz);
        // pow(0, y) is undefined in GLSL; the limit is 0 for shininess > 0.
        s += d > 0.0 ? frame.material.z * pow(d, frame.material.w) : 0.0;
    }
    return s;
}

// atan2(y, x) for y, x >= 0, to 1-2 ulp: Cephes' atanf (its range reduction at tan(pi/8)
// and tan(3pi/8), taken on y and x so no quotient is formed first), written with selects.
// GLSL's atan on lavapipe is NIR's 11th-degree polynomial, off by up to 3.3e-6 rad (at
// 45 degrees), which a slerp turns into a normal error of the same size: issue 17's L3.
float atan_pos(float y, float x) {
    bool big = y > 2.414213562373095 * x, mid = y > 0.4142135623730950 * x;
    float num = big ? -x : (mid ? y - x : y);
    float den = big ? y : (mid ? y + x : x);
    float u = den > 0.0 ? num / den : 0.0;
    float z = u * u;
    float p = (((8.05374449538e-2 * z - 1.38776856032e-1) * z + 1.99777106478e-1) * z - 3.33329491539e-1) * z;
    return (big ? 1.5707963267948966 : (mid ? 0.7853981633974483 : 0.0)) + (p * u + u);
}

// Stable angle between two unit vectors (SPEC §3): never acos of a dot product.
float angle_between(vec3 a, vec3 b) { return 2.0 * atan_pos(length(a - b), length(a + b)); }

// The unit vector in the plane of a and b, orthogonal to a, towards b (Gram-Schmidt); 0 for
// (nearly) parallel a and b, where slerp() does not read it.
vec3 slerp_axis(vec3 a, vec3 b) {
    vec3 d = b - dot(a, b) * a;
    float dd = dot(d, d);
    return dd > 1e-30 ? d * inversesqrt(dd) : vec3(0.0);
}

// SPEC §3 slerp, written as the rotation of a towards b by t theta in their plane:
//     slerp(a, b, t) = cos(t theta) a + sin(t theta) e,   e = slerp_axis(a, b),
// the same function as sin((1-t) theta)/sin theta a + sin(t theta)/sin theta b, but
// well conditioned: an error in theta rotates the result by t times it, where the quotient
// form turns it into an error of about 1/(pi - theta) times it (issue 17's L3, near 180
// degrees), and nothing divides by sin theta. theta and e are given (the edge slerps take
// them per triangle from the geometry shader). Beyond pi - 1e-3 the project rule: the
// nearest endpoint; below SB_LERP_THETA_GLSL the lerp (SPEC §3).
vec3 slerp_axis_theta(vec3 a, vec3 b, vec3 e, float t, float theta) {
    if (theta > SB_EA_OPPOSITE_THETA) return t < 0.5 ? a : b;
    if (theta < SB_LERP_THETA_GLSL) return mix(a, b, t);
    float phi = t * theta;
    return cos(phi) * a + sin(phi) * e;
}

vec3 slerp(vec3 a, vec3 b, float t) { return slerp_axis_theta(a, b, slerp_axis(a, b), t, angle_between(a, b)); }
