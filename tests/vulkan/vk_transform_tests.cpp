// tests/vulkan/vk_transform_tests.cpp: the host transform (issue 17, vk_scene.cpp) gives, bit
// for bit, what the soft path's stages give (stages.h: model-view and projection through
// sb_transform_point, sb_perspective_divide, sb_viewport, sb_snap256), on every vertex.
//
// write_positions runs four vertices at a time in vector lanes (a mesh's last block padded), so the
// expected values here are computed one vertex at a time from stages.c, in the form the
// position stream holds (vk_scene.cpp's file comment): the window form (X/256 - tx)/sx,
// (Y/256 - ty)/sy, z, 1 where the vertex is in front of the near plane and within 2^15 px of
// the image centre; else the clip form, and the clip form again in the vertex's copy slot.
// The cases: 1,000,003 random vertices of a perspective camera (in and out of the frustum,
// behind the eye, on the w = 0 plane, up to 1e7 units out), a screen camera's window pixels
// with exact half-1/256 ties (nearbyint's half-to-even), and meshes of 1 to 9 vertices (one
// partial block, and whole blocks before one). No device: the transform is host code.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "stages.h"
#include "vk_pipeline.hpp"
#include "vk_scene.hpp"

namespace {

using sb::vk::SceneGeometry;
using sb::vk::Viewport;
using sb::vk::viewport_of_span;

struct Mesh {
    std::vector<double> pos, nrm;
    std::vector<uint32_t> idx;
};

// The stream position of one vertex as stages.c computes it.
void expected(const sb_scene &sc, const sb_mesh &m, const Viewport &v, int w, int h, const double *p, float window[4],
              float clipf[4], bool *window_form) {
    double mv[16], in[4] = {p[0], p[1], p[2], 1.0}, eye[4], clip[4];
    sb_mat_mul(mv, sc.camera.view, m.model);
    double win[3];
    bool front;
    if (sc.camera.kind == SB_CAMERA_SCREEN) {
        sb_transform_point(mv, in, clip);
        win[0] = clip[0], win[1] = clip[1], win[2] = clip[2];
        front = clip[2] >= 0.0;
        clipf[0] = float((clip[0] - v.tx) / v.sx);
        clipf[1] = float((clip[1] - v.ty) / v.sy);
        clipf[2] = float(clip[2]);
        clipf[3] = 1.0f;
    } else {
        sb_transform_point(mv, in, eye);
        sb_transform_point(sc.camera.proj, eye, clip);
        double ndc[3];
        sb_perspective_divide(clip, ndc);
        sb_viewport(ndc, w, h, win);
        front = clip[2] + clip[3] >= 0.0 && clip[3] > 0.0;
        clipf[0] = float(clip[0] * (0.5 * w) / v.sx);
        clipf[1] = float(-clip[1] * (0.5 * h) / v.sy);
        clipf[2] = float(0.5 * (clip[2] + clip[3]));
        clipf[3] = float(clip[3]);
    }
    double x = sb_snap256(win[0]) / 256.0, y = sb_snap256(win[1]) / 256.0;
    window[0] = float((x - v.tx) / v.sx);
    window[1] = float((y - v.ty) / v.sy);
    window[2] = float(win[2]);
    window[3] = 1.0f;
    *window_form = front && std::isfinite(win[2]) && std::fabs(x - v.tx) < 32768.0 && std::fabs(y - v.ty) < 32768.0;
}

bool same_bits(const float *a, const float *b) {
    for (int i = 0; i < 4; ++i) {
        if (std::isnan(a[i]) && std::isnan(b[i])) continue;
        if (std::memcmp(&a[i], &b[i], sizeof(float)) != 0) return false;
    }
    return true;
}

// Builds the geometry of the meshes, runs write_positions into a stream of stride 5 (not 4,
// so a lane writing the wrong vertex's slot shows), and checks every stream vertex.
void check(const sb_scene &sc, std::vector<Mesh> &meshes, int w, int h, const Viewport &v) {
    std::vector<sb_mesh> sm(meshes.size());
    for (size_t i = 0; i < meshes.size(); ++i) {
        sb_mesh &m = sm[i];
        m = sc.meshes ? sc.meshes[0] : sb_mesh{};
        m.positions = meshes[i].pos.data();
        m.normals = meshes[i].nrm.data();
        m.vertex_count = meshes[i].pos.size() / 3;
        m.indices = meshes[i].idx.data();
        m.triangle_count = meshes[i].idx.size() / 3;
    }
    sb_scene s = sc;
    s.meshes = sm.data();
    s.mesh_count = sm.size();
    SceneGeometry g = sb::vk::build_geometry(s, w, h, v, true);
    const size_t stride = 5;
    std::vector<float> out(g.stream_vertices * stride, -7.0f);
    sb::vk::write_positions(g, out.data(), stride);
    size_t base = 0, bad = 0, windowed = 0, copies = 0;
    for (size_t mi = 0; mi < sm.size(); ++mi) {
        for (size_t k = 0; k < sm[mi].vertex_count; ++k) {
            size_t vi = base + k;
            float win[4], clipf[4];
            bool wf;
            expected(s, sm[mi], v, w, h, sm[mi].positions + 3 * k, win, clipf, &wf);
            EXPECT_EQ(bool(g.window_form[vi]), wf) << "vertex " << vi;
            windowed += wf;
            const float *got = &out[vi * stride];
            if (!same_bits(got, wf ? win : clipf) && ++bad <= 5)
                ADD_FAILURE() << "mesh " << mi << " vertex " << k << ": got " << got[0] << ' ' << got[1] << ' '
                              << got[2] << ' ' << got[3] << ", stages.c gives " << (wf ? win : clipf)[0] << ' '
                              << (wf ? win : clipf)[1] << ' ' << (wf ? win : clipf)[2] << ' ' << (wf ? win : clipf)[3];
            if (g.copy_slot[vi] != UINT32_MAX) {
                ++copies;
                if (!same_bits(&out[size_t(g.copy_slot[vi]) * stride], clipf) && ++bad <= 5)
                    ADD_FAILURE() << "mesh " << mi << " vertex " << k << ": its clip-form copy differs";
            }
        }
        base += sm[mi].vertex_count;
    }
    EXPECT_EQ(bad, 0u);
    // The cases must reach both forms (and the copies), or they test less than they say.
    if (base > 100) {
        EXPECT_GT(windowed, base / 4);
        EXPECT_LT(windowed, base);
        EXPECT_GT(copies, 0u);
    }
}

sb_scene perspective_scene() {
    sb_scene s{};
    s.camera.kind = SB_CAMERA_PERSPECTIVE;
    double eye[3] = {0.3, -0.2, 4.0}, target[3] = {0.0, 0.1, 0.0}, up[3] = {0.0, 1.0, 0.0};
    sb_mat_lookat(s.camera.view, eye, target, up);
    sb_mat_frustum(s.camera.proj, -0.41, 0.41, -0.35, 0.35, 1.0, 50.0);
    return s;
}

Mesh random_mesh(std::mt19937_64 &rng, size_t n, bool screen) {
    Mesh m;
    std::uniform_real_distribution<double> u(-1.0, 1.0), lg(0.0, 7.0);
    std::uniform_int_distribution<int> kind(0, 9), pix(-40000 * 256, 40000 * 256);
    for (size_t k = 0; k < n; ++k) {
        double p[3];
        int c = kind(rng);
        if (screen) { // window pixels: on the 1/256 grid's half steps (ties), or anywhere
            for (int i = 0; i < 2; ++i) p[i] = c < 5 ? (pix(rng) + 0.5) / 256.0 : u(rng) * (c < 8 ? 600.0 : 1e6);
            p[2] = c == 9 ? -0.25 : 0.5 * (u(rng) + 1.0);
        } else if (c < 6) { // in or near the frustum
            for (int i = 0; i < 3; ++i) p[i] = 2.5 * u(rng);
        } else if (c < 8) { // far out, behind the eye included
            double r = std::pow(10.0, lg(rng));
            for (int i = 0; i < 3; ++i) p[i] = r * u(rng);
        } else if (c < 9) { // on the eye plane (w = 0 after the view) and near it
            for (int i = 0; i < 3; ++i) p[i] = 3.0 * u(rng);
            p[2] = 4.0 + (k % 3 == 0 ? 0.0 : 1e-9 * u(rng));
        } else { // within 1e-6 of the model's z axis, at every depth
            p[0] = 1e-6 * u(rng), p[1] = 1e-6 * u(rng), p[2] = 100.0 * u(rng);
        }
        m.pos.insert(m.pos.end(), p, p + 3);
        double nz[3] = {0.0, 0.0, 1.0};
        m.nrm.insert(m.nrm.end(), nz, nz + 3);
    }
    std::uniform_int_distribution<uint32_t> vi(0, uint32_t(n - 1));
    for (size_t t = 0; t < n; ++t)
        for (int c = 0; c < 3; ++c) m.idx.push_back(vi(rng));
    return m;
}

TEST(HostTransform, MatchesTheSoftStagesBitForBitOnAMillionVertices) {
    std::mt19937_64 rng(20261224);
    sb_scene s = perspective_scene();
    sb_mesh model{};
    double scale[3] = {1.5, 0.75, 1.25}, rot[3] = {20.0, -35.0, 10.0}, tr[3] = {0.1, -0.3, 0.2};
    sb_mat_model(model.model, scale, rot, tr);
    s.meshes = &model;
    s.mesh_count = 1;
    std::vector<Mesh> meshes;
    meshes.push_back(random_mesh(rng, 1000003, false));
    check(s, meshes, 640, 480, viewport_of_span(640, 480, 16384.0, 16384.0)); // lavapipe's guard band
}

TEST(HostTransform, ScreenCameraTiesRoundHalfToEven) {
    std::mt19937_64 rng(7);
    sb_scene s{};
    s.camera.kind = SB_CAMERA_SCREEN;
    sb_mat_identity(s.camera.view);
    sb_mat_identity(s.camera.proj);
    sb_mesh model{};
    sb_mat_identity(model.model);
    s.meshes = &model;
    s.mesh_count = 1;
    std::vector<Mesh> meshes;
    meshes.push_back(random_mesh(rng, 200001, true));
    check(s, meshes, 1031, 517, viewport_of_span(1031, 517, 1031.0 * 8, 517.0 * 8)); // scales not powers of two
}

TEST(HostTransform, ShortMeshesFillPartialBlocks) {
    std::mt19937_64 rng(3);
    sb_scene s = perspective_scene();
    sb_mesh model{};
    sb_mat_identity(model.model);
    s.meshes = &model;
    s.mesh_count = 1;
    std::vector<Mesh> meshes;
    for (size_t n : {1, 2, 3, 4, 5, 7, 9}) meshes.push_back(random_mesh(rng, n, false));
    check(s, meshes, 96, 96, viewport_of_span(96, 96, 96.0 * 64, 96.0 * 64)); // scales not powers of two
}

} // namespace
