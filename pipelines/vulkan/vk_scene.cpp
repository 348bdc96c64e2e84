// pipelines/vulkan/vk_scene.cpp: the host transform (issue 17), the index list and vertex
// streams, the fallback checks, one draw per mesh, and the frame's uniform block.
//
// The host transform. Every frame, each vertex goes through the soft path's own stages in
// double (stages.h: model-view, projection, divide, viewport, snap to 1/256 px), so the two
// backends start every frame from bit-identical window positions. A vertex reaches the GPU
// in one of two forms (Vulkan clip coordinates either way):
// - window form, for the triangles that need no clipping: (X - tx)/sx, (Y - ty)/sy, z, 1
//   with X, Y the snapped window position. The viewport scale s is a power of two
//   (vk_pipeline.cpp) and |X - tx| < 2^15, so the float is exact and lavapipe's
//   x * s + t returns X exactly: its coverage and its attribute planes (which it takes from
//   the float positions, llvmpipe lp_state_setup.c) are both the snapped triangle's, as on
//   the soft path. Nothing is left for float32 to cancel: far geometry (issue 17, L2)
//   renders like near geometry, and slivers (L1) get the soft path's attribute planes.
// - clip form, for triangles with a vertex behind the near plane or beyond 2^15 px of the
//   image centre: the GL clip coordinates mapped to Vulkan's (x, y scaled to the viewport,
//   z' = (z + w)/2), computed in double and rounded once. lavapipe clips these; SPEC §1
//   asks only for agreeing coverage and finite shades on clipped triangles.
// A vertex that a window-form and a clip-form triangle share gets a clip-form copy.
#include "vk_scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>

#include "stages.h"
#include "vk_backend.hpp"

namespace sb::vk {

namespace {

constexpr double kExactRange = 32768.0; // 2^15 px: the 1/256 grid is exact in float within it
constexpr uint32_t kNone = UINT32_MAX;

// One point through a column-major 4x4 with w = 1: sb_transform_point's arithmetic in its
// order (stages.c), inlined because it runs for every vertex of every frame. This file is
// compiled with -ffp-contract=off (no fused multiply-add, as stages.c is built), so the
// results are bit-identical (checked on 1e6 random vertices, far cameras included).
inline void point_w1(const double m[16], const double p[3], double out[4]) {
    for (int r = 0; r < 4; ++r) out[r] = m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r] * 1.0;
}

inline void point(const double m[16], const double p[4], double out[4]) {
    for (int r = 0; r < 4; ++r) out[r] = m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r] * p[3];
}

// GL clip coordinates of vertex p (screen cameras: window x, y, depth and 1), as soft.c:
// model-view, then projection, in two stages.
inline void clip_of(const SceneGeometry &g, const MeshTransform &t, const double *p, double clip[4]) {
    if (g.screen) {
        point_w1(t.mv, p, clip);
        return;
    }
    double eye[4];
    point_w1(t.mv, p, eye);
    point(t.proj, eye, clip);
}

// The window form; false where the vertex needs the clip form. The divide, viewport and
// snap are sb_perspective_divide, sb_viewport and sb_snap256 written out.
inline bool window_form(const SceneGeometry &g, const double clip[4], float out[4]) {
    double win[3];
    bool front;
    if (g.screen) {
        win[0] = clip[0], win[1] = clip[1], win[2] = clip[2];
        front = clip[2] >= 0.0; // window depth >= 0 (soft.c's near plane for screen cameras)
    } else {
        front = clip[2] + clip[3] >= 0.0 && clip[3] > 0.0; // z_clip >= -w (SPEC §1)
        double nx = clip[0] / clip[3], ny = clip[1] / clip[3], nz = clip[2] / clip[3];
        win[0] = (nx + 1.0) * 0.5 * g.width;
        win[1] = (1.0 - ny) * 0.5 * g.height;
        win[2] = (nz + 1.0) * 0.5;
    }
    double x = std::nearbyint(win[0] * 256.0) / 256.0, y = std::nearbyint(win[1] * 256.0) / 256.0;
    const Viewport &v = g.vp;
    out[0] = float((x - v.tx) / v.sx);
    out[1] = float((y - v.ty) / v.sy);
    out[2] = float(win[2]);
    out[3] = 1.0f;
    return front && std::isfinite(win[2]) && std::fabs(x - v.tx) < kExactRange && std::fabs(y - v.ty) < kExactRange;
}

void clip_form(const SceneGeometry &g, const double clip[4], float out[4]) {
    const Viewport &v = g.vp;
    if (g.screen) {
        out[0] = float((clip[0] - v.tx) / v.sx);
        out[1] = float((clip[1] - v.ty) / v.sy);
        out[2] = float(clip[2]);
        out[3] = 1.0f;
        return;
    }
    out[0] = float(clip[0] * (0.5 * g.width) / v.sx);
    out[1] = float(-clip[1] * (0.5 * g.height) / v.sy);
    out[2] = float(0.5 * (clip[2] + clip[3]));
    out[3] = float(clip[3]);
}

// Option B's matrix: (object - origin) -> Vulkan clip, in double, for the vertex shader.
void gpu_matrix(const SceneGeometry &g, const MeshTransform &t, float out[16]) {
    const Viewport &v = g.vp;
    double to_vk[16], m[16], shift[16], tmp[16];
    sb_mat_identity(to_vk);
    if (g.screen) { // window pixels -> Vulkan clip: ((x - tx)/sx, (y - ty)/sy, z, 1)
        to_vk[0] = 1.0 / v.sx;
        to_vk[12] = -v.tx / v.sx;
        to_vk[5] = 1.0 / v.sy;
        to_vk[13] = -v.ty / v.sy;
        std::memcpy(m, t.mv, sizeof m);
    } else { // GL clip -> Vulkan clip: x W/(2 sx), -y H/(2 sy), (z + w)/2, w
        to_vk[0] = 0.5 * g.width / v.sx;
        to_vk[5] = -0.5 * g.height / v.sy;
        to_vk[10] = 0.5;
        to_vk[14] = 0.5;
        sb_mat_mul(m, t.proj, t.mv);
    }
    sb_mat_identity(shift);
    for (int i = 0; i < 3; ++i) shift[12 + i] = t.origin[i];
    sb_mat_mul(tmp, m, shift);
    sb_mat_mul(m, to_vk, tmp);
    for (int i = 0; i < 16; ++i) out[i] = float(m[i]);
}

// The squared distance from the origin to the triangle a b c (Ericson, Real-Time Collision
// Detection, 5.1.5, with p = 0): the smallest |sum b_i n_i|^2 over the barycentric simplex.
double dist2_to_origin(const double a[3], const double b[3], const double c[3]) {
    auto dot = [](const double *u, const double *v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; };
    auto at = [&](double u, double v, double w, double *out) {
        for (int i = 0; i < 3; ++i) out[i] = u * a[i] + v * b[i] + w * c[i];
        return dot(out, out);
    };
    double ab[3], ac[3], ap[3], bp[3], cp[3], q[3];
    for (int i = 0; i < 3; ++i) ab[i] = b[i] - a[i], ac[i] = c[i] - a[i], ap[i] = -a[i], bp[i] = -b[i], cp[i] = -c[i];
    double d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return dot(a, a);
    double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return dot(b, b);
    double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        double v = d1 / (d1 - d3);
        return at(1 - v, v, 0, q);
    }
    double d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return dot(c, c);
    double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        double w = d2 / (d2 - d6);
        return at(1 - w, 0, w, q);
    }
    double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return at(0, 1 - w, w, q);
    }
    double denom = 1.0 / (va + vb + vc);
    double v = vb * denom, w = vc * denom;
    return at(1 - v - w, v, w, q);
}

bool outside_viewport_window(const Viewport &v, const float p[4]) {
    double x = double(p[0]) * v.sx + v.tx, y = double(p[1]) * v.sy + v.ty;
    return x < v.x0 || x > v.x1 || y < v.y0 || y > v.y1;
}

// SceneGeometry::far_corner for a window-form triangle (x, y on the host's 1/256 grid; with
// option B the host's positions stand in for the GPU's, within float rounding).
bool far_corner(const Viewport &vp, const std::vector<float> &form, const uint32_t v[3]) {
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (int k = 0; k < 3; ++k) {
        const float *p = &form[4 * size_t(v[k])];
        double w[2] = {double(p[0]) * vp.sx + vp.tx, double(p[1]) * vp.sy + vp.ty};
        for (int i = 0; i < 2; ++i) lo[i] = std::min(lo[i], w[i]), hi[i] = std::max(hi[i], w[i]);
    }
    bool past_origin = lo[0] < 0 || lo[1] < 0;
    bool first_tile = hi[0] < kFbOriginTile && hi[1] < kFbOriginTile;
    return past_origin && first_tile && std::hypot(hi[0] - lo[0], hi[1] - lo[1]) >= kFarCornerReach;
}

bool outside_viewport_clip(const float p[4]) { return !(p[3] > 0) || std::fabs(p[0]) > p[3] || std::fabs(p[1]) > p[3]; }

// The host transform, four vertices at a time: clip_of's and window_form's arithmetic in
// their order, lane by lane, in GCC's vector extension (four doubles: one AVX register, or
// two SSE2 ones in the default clone). Each lane rounds exactly as the scalar code does:
// -ffp-contract=off covers vector code too, and SB_V_NEARBYINT is nearbyint in the default
// rounding mode. Lanes whose vertex needs the clip form or has a clip-form copy also go
// through clip_form, from the lane's clip coordinates.
#pragma GCC diagnostic ignored "-Wpsabi" // the vectors never cross a non-inlined call
using v4d = double __attribute__((vector_size(32)));
using v4i = long long __attribute__((vector_size(32)));

// Round half to even, as nearbyint in the default mode: below 2^52, |x| + 2^52 has an ulp
// of 1, so the addition rounds |x| to an integer (ties to the even one, 2^52 being even)
// and the subtraction is exact; the sign is put back (so -0.3 gives -0, as nearbyint does).
// At or above 2^52, and for NaN and infinities, x is returned as it is (it is integral).
// A macro, not a function: a v4d return from a function compiled without AVX is a
// different ABI, which clang refuses (and GCC warns of) in the default clone.
#define SB_V_NEARBYINT(x)                                               \
    ({                                                                  \
        const v4i sign_ = {INT64_MIN, INT64_MIN, INT64_MIN, INT64_MIN}; \
        const v4d big_ = {0x1p52, 0x1p52, 0x1p52, 0x1p52}, x_ = (x);    \
        v4d t_ = (v4d)((v4i)x_ & ~sign_);                               \
        v4d r_ = (v4d)((v4i)((t_ + big_) - big_) | ((v4i)x_ & sign_));  \
        t_ < big_ ? r_ : x_;                                            \
    })

// Every vertex of the mesh t, four at a time; the last block's missing lanes repeat its
// first vertex and are not stored.
__attribute__((target_clones("avx2", "default"))) void transform_mesh(const SceneGeometry &g, const MeshTransform &t,
                                                                      const double *pos, float *dst, size_t stride) {
    const Viewport &v = g.vp;
    const double *mv = t.mv, *pj = t.proj;
    for (size_t k = 0; k < t.count; k += 4) {
        size_t lanes = t.count - k < 4 ? t.count - k : 4;
        const double *p = pos + 3 * k;
        double pad[12];
        if (lanes < 4) {
            for (size_t i = 0; i < 12; ++i) pad[i] = p[i < 3 * lanes ? i : i % 3];
            p = pad;
        }
        v4d p0 = {p[0], p[3], p[6], p[9]}, p1 = {p[1], p[4], p[7], p[10]}, p2 = {p[2], p[5], p[8], p[11]};
        v4d c[4];
        for (int r = 0; r < 4; ++r) c[r] = mv[r] * p0 + mv[4 + r] * p1 + mv[8 + r] * p2 + mv[12 + r] * 1.0;
        v4d w0, w1, w2;
        if (g.screen) {
            w0 = c[0], w1 = c[1], w2 = c[2];
        } else {
            v4d e[4] = {c[0], c[1], c[2], c[3]};
            for (int r = 0; r < 4; ++r) c[r] = pj[r] * e[0] + pj[4 + r] * e[1] + pj[8 + r] * e[2] + pj[12 + r] * e[3];
            v4d nx = c[0] / c[3], ny = c[1] / c[3], nz = c[2] / c[3];
            w0 = (nx + 1.0) * 0.5 * double(g.width);
            w1 = (1.0 - ny) * 0.5 * double(g.height);
            w2 = (nz + 1.0) * 0.5;
        }
        v4d x = SB_V_NEARBYINT(w0 * 256.0) / 256.0, y = SB_V_NEARBYINT(w1 * 256.0) / 256.0;
        v4d ox = (x - v.tx) / v.sx, oy = (y - v.ty) / v.sy;
        for (size_t l = 0; l < lanes; ++l) {
            size_t vi = t.first + k + l;
            float *o = dst + vi * stride;
            double clip[4] = {c[0][l], c[1][l], c[2][l], c[3][l]};
            if (g.window_form[vi]) {
                o[0] = float(ox[l]);
                o[1] = float(oy[l]);
                o[2] = float(w2[l]);
                o[3] = 1.0f;
            } else {
                clip_form(g, clip, o);
            }
            if (g.copy_slot[vi] != kNone) clip_form(g, clip, dst + size_t(g.copy_slot[vi]) * stride);
        }
    }
}

} // namespace

SceneGeometry build_geometry(const sb_scene &scene, int width, int height, const Viewport &vp, bool host_transform) {
    SceneGeometry g;
    g.scene = &scene;
    g.width = width;
    g.height = height;
    g.vp = vp;
    g.host_transform = host_transform;
    g.screen = scene.camera.kind == SB_CAMERA_SCREEN;
    size_t nv = 0, ni = 0;
    for (size_t m = 0; m < scene.mesh_count; ++m) {
        nv += scene.meshes[m].vertex_count;
        ni += 3 * scene.meshes[m].triangle_count;
    }
    // Copies at most double the vertices; every stream index must fit 32 bits.
    if (2 * nv > size_t(INT32_MAX) || ni > size_t(UINT32_MAX))
        throw Failure(2, "vulkan: the scene has too many vertices or triangles for 32-bit indices");
    g.scene_vertices = nv;

    // Per mesh: the transforms (SPEC §1) and the eye-space normal matrix.
    std::vector<double> eye_n(3 * nv);
    std::vector<float> form(4 * nv);
    g.window_form.assign(nv, 0);
    g.copy_slot.assign(nv, kNone);
    size_t base = 0;
    std::vector<std::array<double, 9>> normal3(scene.mesh_count);
    for (size_t m = 0; m < scene.mesh_count; ++m) {
        const sb_mesh &mesh = scene.meshes[m];
        MeshTransform t;
        sb_mat_mul(t.mv, scene.camera.view, mesh.model);
        std::memcpy(t.proj, scene.camera.proj, sizeof t.proj);
        t.first = base;
        t.count = mesh.vertex_count;
        if (mesh.vertex_count) { // option B's origin: the centre of the object-space box
            double lo[3], hi[3];
            for (int i = 0; i < 3; ++i) lo[i] = hi[i] = mesh.positions[i];
            for (size_t k = 0; k < mesh.vertex_count; ++k)
                for (int i = 0; i < 3; ++i) {
                    lo[i] = std::min(lo[i], mesh.positions[3 * k + i]);
                    hi[i] = std::max(hi[i], mesh.positions[3 * k + i]);
                }
            for (int i = 0; i < 3; ++i) t.origin[i] = 0.5 * lo[i] + 0.5 * hi[i];
        }
        double *n3 = normal3[m].data();
        if (sb_mat_normal(n3, t.mv) != 0)
            throw Failure(2, "vulkan: mesh " + std::to_string(m) + " has a singular model-view matrix");
        for (size_t k = 0; k < mesh.vertex_count; ++k) {
            double clip[4];
            clip_of(g, t, mesh.positions + 3 * k, clip);
            g.window_form[base + k] = window_form(g, clip, &form[4 * (base + k)]) ? 1 : 0;
            if (!g.window_form[base + k]) clip_form(g, clip, &form[4 * (base + k)]);
            sb_transform_normal(n3, mesh.normals + 3 * k, &eye_n[3 * (base + k)]);
        }
        g.meshes.push_back(t);
        base += mesh.vertex_count;
    }

    // The index list in file order; clip-form triangles take clip-form copies of shared
    // vertices. The checks of fallback.glsl on the way.
    g.indices.resize(ni);
    g.clipped.assign(ni / 3, 0);
    uint32_t next_copy = uint32_t(nv);
    size_t i_at = 0;
    base = 0;
    for (size_t m = 0; m < scene.mesh_count; ++m) {
        const sb_mesh &mesh = scene.meshes[m];
        DrawCall dc;
        dc.first_index = uint32_t(i_at);
        dc.index_count = uint32_t(3 * mesh.triangle_count);
        for (size_t t = 0; t < mesh.triangle_count; ++t) {
            uint32_t v[3];
            for (int k = 0; k < 3; ++k) v[k] = uint32_t(base + mesh.indices[3 * t + k]);
            bool all_window = g.window_form[v[0]] && g.window_form[v[1]] && g.window_form[v[2]];
            bool windowed = all_window;             // the host holds all three window positions
            if (!host_transform) all_window = true; // option B: the GPU clips everything itself
            for (int k = 0; k < 3; ++k) {
                const float *p = &form[4 * v[k]];
                if (all_window || !g.window_form[v[k]]) {
                    g.indices[i_at + k] = v[k];
                } else {
                    if (g.copy_slot[v[k]] == kNone) g.copy_slot[v[k]] = next_copy++;
                    g.indices[i_at + k] = g.copy_slot[v[k]];
                }
                bool out = g.window_form[v[k]] ? outside_viewport_window(vp, p) : outside_viewport_clip(p);
                if (out) g.clipped[i_at / 3] = 1;
            }
            if (g.clipped[i_at / 3]) g.beyond_viewport = true;
            if (!all_window) ++g.clip_form_triangles;
            if (!g.far_corner) g.far_corner = !windowed || g.clipped[i_at / 3] || far_corner(vp, form, v);
            if (!g.phong_rule && dist2_to_origin(&eye_n[3 * v[0]], &eye_n[3 * v[1]], &eye_n[3 * v[2]]) < 1e-6)
                g.phong_rule = true;
            i_at += 3;
        }
        // DrawPush: the normal matrix scaled so that its largest entry is 1 (the normal is
        // normalized after it; a model scaled by 1e30 has a normal matrix of ~1e-30, whose
        // products underflow float32 and gave NaN normals: issue 17's "scaled" category).
        const double *n3 = normal3[m].data();
        double big = 0;
        for (int i = 0; i < 9; ++i) big = std::max(big, std::fabs(n3[i]));
        for (int col = 0; col < 3; ++col) {
            for (int r = 0; r < 3; ++r) dc.push.normal[col * 4 + r] = float(n3[col * 3 + r] / big);
            dc.push.normal[col * 4 + 3] = 0.0f;
        }
        if (!host_transform) gpu_matrix(g, g.meshes[m], dc.push.mvp);
        dc.push.first_index = int32_t(dc.first_index);
        dc.push.vertex_offset = 0;
        if (dc.index_count) g.draws.push_back(dc);
        g.triangles += mesh.triangle_count;
        base += mesh.vertex_count;
    }
    g.stream_vertices = next_copy;
    return g;
}

void write_positions(const SceneGeometry &g, float *dst, size_t stride) {
    const sb_scene &scene = *g.scene;
    for (size_t m = 0; m < g.meshes.size(); ++m) {
        const MeshTransform &t = g.meshes[m];
        const double *pos = scene.meshes[m].positions;
        if (!g.host_transform) { // option B: camera-relative object positions, once
            for (size_t k = 0; k < t.count; ++k) {
                float *o = dst + (t.first + k) * stride;
                for (int i = 0; i < 3; ++i) o[i] = float(pos[3 * k + i] - t.origin[i]);
                o[3] = 1.0f;
            }
            continue;
        }
        transform_mesh(g, t, pos, dst, stride);
    }
}

void write_normals(const SceneGeometry &g, float *dst, size_t stride) {
    const sb_scene &scene = *g.scene;
    for (size_t m = 0; m < g.meshes.size(); ++m) {
        const MeshTransform &t = g.meshes[m];
        const double *nrm = scene.meshes[m].normals;
        for (size_t k = 0; k < t.count; ++k) {
            size_t v = t.first + k;
            for (int i = 0; i < 3; ++i) dst[v * stride + i] = float(nrm[3 * k + i]);
            if (g.copy_slot[v] != kNone)
                for (int i = 0; i < 3; ++i) dst[size_t(g.copy_slot[v]) * stride + i] = float(nrm[3 * k + i]);
        }
    }
}

gpu::Frame frame_block(const sb_scene &scene, const Viewport &vp) {
    gpu::Frame f{};
    for (int j = 0; j < 3; ++j) {
        f.light[j] = float(scene.light_eye[j]);
        f.half_vec[j] = float(scene.half_eye[j]);
    }
    f.material[0] = float(scene.material.ka);
    f.material[1] = float(scene.material.kd);
    f.material[2] = float(scene.material.ks);
    f.material[3] = float(scene.material.shininess);
    f.viewport[0] = float(vp.sx);
    f.viewport[1] = float(vp.sy);
    f.viewport[2] = float(vp.tx);
    f.viewport[3] = float(vp.ty);
    return f;
}

} // namespace sb::vk
