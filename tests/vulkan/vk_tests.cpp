// tests/vulkan/vk_tests.cpp: the Vulkan backend on lavapipe (issue 3).
//
// Run twice by ctest: plainly, and with SB_VK_VALIDATION=1, where every test also fails
// on any validation error or warning other than a performance hint.
#include <gtest/gtest.h>
#include <vulkan/vulkan.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "scene.hpp"
#include "soft.h"
#include "vk_backend.hpp"
#include "vk_context.hpp"
#include "vk_test_util.hpp"

namespace {

using sb::vk::Failure;

sb::vk::Context &shared_context() {
    static std::unique_ptr<sb::vk::Context> ctx = sb::vk::create_context({});
    return *ctx;
}

class Vk : public ::testing::Test {
  protected:
    void SetUp() override { before_ = sb::vk::validation_messages(shared_context()); }
    void TearDown() override {
        EXPECT_EQ(sb::vk::validation_messages(shared_context()), before_)
            << "validation errors or warnings (see stderr)";
    }
    int before_ = 0;
};

struct Frame {
    sb::vk::Readback vk;
    std::vector<float> soft_shade;
    std::vector<uint8_t> soft_cov, soft_skip;
    size_t n = 0;
};

sb::vk::Readback render_vk(const sb_scene &s, sb_interp interp, int w, int h, bool normals = false) {
    sb::vk::Renderer r(shared_context(), s, interp, w, h, normals);
    r.draw();
    sb::vk::Readback out;
    r.read(out);
    return out;
}

Frame render_both(const sb_scene &s, sb_interp interp, int w, int h) {
    Frame f;
    f.vk = render_vk(s, interp, w, h);
    sb_soft *soft = sb_soft_create();
    EXPECT_EQ(sb_soft_render(soft, &s, interp, w, h, SB_SOFT_SKIP), SB_OK);
    sb_soft_frame sf{};
    sb_soft_get_frame(soft, &sf);
    f.n = size_t(w) * size_t(h);
    f.soft_shade.assign(sf.shade, sf.shade + f.n);
    f.soft_cov.assign(sf.covered, sf.covered + f.n);
    f.soft_skip.assign(sf.skip, sf.skip + f.n);
    sb_soft_destroy(soft);
    return f;
}

void expect_in_range(const sb_scene &s, const sb::vk::Readback &r) {
    // 1e-4 of slack: lavapipe interpolates from its unsnapped float positions, so a pixel at
    // a triangle's edge can see the vertex shades extrapolated by a hair (-2e-5 was seen).
    double hi = s.material.ka + s.material.kd + s.material.ks + 1e-4;
    size_t bad = 0;
    for (size_t i = 0; i < r.shade.size(); ++i)
        if ((r.covered[i] && !(r.shade[i] >= -1e-4 && r.shade[i] <= hi)) ||
            (!r.covered[i] && r.shade[i] != 0.0f)) {
            if (++bad <= 3)
                std::printf("    bad pixel (%zu, %zu): shade %.9g covered %d\n", i % size_t(r.width),
                            i / size_t(r.width), double(r.shade[i]), int(r.covered[i]));
        }
    EXPECT_EQ(bad, 0u) << "shades not finite / out of [0, ka+kd+ks], or nonzero where uncovered";
}

void expect_agree(const sb_scene &s, sb_interp interp, int w, int h, const char *what) {
    Frame f = render_both(s, interp, w, h);
    sbt::Compare c = sbt::compare(f.n, f.vk.shade.data(), f.vk.covered.data(), f.soft_shade.data(),
                                  f.soft_cov.data(), f.soft_skip.data());
    std::printf("  %s %s %dx%d: %s\n", what, sb_interp_name(interp), w, h, c.str().c_str());
    EXPECT_GT(c.both_px, 0u);
    EXPECT_TRUE(c.coverage_ok()) << c.str();
    EXPECT_TRUE(c.shade_ok()) << c.str();
    expect_in_range(s, f.vk);
}

const sb_interp kInterps[] = {SB_INTERP_GOURAUD, SB_INTERP_PHONG, SB_INTERP_EA};

} // namespace

TEST_F(Vk, ContextIsLavapipe) {
    sb::vk::DeviceInfo d = sb::vk::device_info(shared_context());
    EXPECT_EQ(d.driver_id, uint32_t(VK_DRIVER_ID_MESA_LLVMPIPE));
    EXPECT_NE(d.name.find("llvmpipe"), std::string::npos) << d.name;
    EXPECT_GT(d.timestamp_period_ns, 0.0);
    EXPECT_NE(sb::vk::shader_cache_state().find("CACHE_DISABLE"), std::string::npos);
    EXPECT_EQ(sb::vk::validation_enabled(shared_context()), std::getenv("SB_VK_VALIDATION") != nullptr &&
                                                               std::string(std::getenv("SB_VK_VALIDATION")) == "1");
}

TEST_F(Vk, ListDevicesIncludesLavapipe) {
    bool found = false;
    for (const sb::vk::DeviceInfo &d : sb::vk::list_devices())
        if (d.driver_id == VK_DRIVER_ID_MESA_LLVMPIPE && d.rejected.empty()) found = true;
    EXPECT_TRUE(found);
}

// Row 0 is the top, and a CCW triangle in the upright image is front-facing (SPEC §1).
TEST_F(Vk, ScreenCameraUprightAndCulling) {
    sbt::OwnedScene s;
    // Window pixels, y down: a triangle in the top-left corner, CCW as seen on screen.
    s.add_mesh({2, 2, 0.5, 2, 20, 0.5, 20, 2, 0.5}, {0, 0, 1, 0, 0, 1, 0, 0, 1}, {0, 1, 2});
    s.desc.camera.kind = SB_CAMERA_SCREEN;
    sb_mat_identity(s.desc.camera.view);
    sb_mat_identity(s.desc.camera.proj);
    s.desc.light_eye[2] = 1.0;
    s.desc.half_eye[2] = 1.0;
    s.desc.material = {0, 1, 0, 32};
    s.desc.cull = SB_CULL_BACK;
    sb::vk::Readback r = render_vk(s.desc, SB_INTERP_GOURAUD, 32, 24);
    EXPECT_EQ(r.covered[3 * 32 + 3], 1) << "the top-left corner must be drawn (upright, front)";
    EXPECT_EQ(r.covered[20 * 32 + 3], 0) << "the bottom of the image must be empty";
    EXPECT_FLOAT_EQ(r.shade[3 * 32 + 3], 1.0f);
    // Reverse the winding: now clockwise on screen, back-facing, culled.
    s.indices[0] = {0, 2, 1};
    s.refresh();
    sb::vk::Readback culled = render_vk(s.desc, SB_INTERP_GOURAUD, 32, 24);
    size_t covered = 0;
    for (uint8_t c : culled.covered) covered += c;
    EXPECT_EQ(covered, 0u);
}

// The SPEC vectors (tests/vectors, independent float64 images), within the cross-backend
// tolerance on lavapipe.
TEST_F(Vk, SpecVectors) {
    std::ifstream manifest(std::string(SB_VECTORS_DIR) + "/manifest.csv");
    ASSERT_TRUE(manifest.good());
    std::string line;
    std::getline(manifest, line); // header
    int rows = 0;
    while (std::getline(manifest, line)) {
        if (line.empty()) continue;
        std::vector<std::string> col;
        std::stringstream ss(line);
        for (std::string c; std::getline(ss, c, ',');) col.push_back(c);
        ASSERT_GE(col.size(), 5u);
        int w = std::stoi(col[1]), h = std::stoi(col[2]);
        sb_interp interp = sb_interp_from_name(col[3].c_str());
        sb::SceneOptions opt;
        opt.width = w;
        opt.height = h;
        sb::Scene scene = sb::load_scene(std::string(SB_VECTORS_DIR) + "/" + col[0], opt);
        sbt::Npy expected = sbt::read_npy(std::string(SB_VECTORS_DIR) + "/" + col[4]);
        ASSERT_EQ(expected.shape.size(), 3u);
        ASSERT_EQ(expected.shape[0], size_t(h));
        ASSERT_EQ(expected.shape[1], size_t(w));
        size_t n = size_t(w) * size_t(h);
        std::vector<float> es(n);
        std::vector<uint8_t> ec(n);
        for (size_t i = 0; i < n; ++i) {
            es[i] = expected.data[2 * i];
            ec[i] = expected.data[2 * i + 1] > 0.5f;
        }
        sb::vk::Readback r = render_vk(scene.desc, interp, w, h);
        sbt::Compare c = sbt::compare(n, r.shade.data(), r.covered.data(), es.data(), ec.data());
        std::printf("  %s %s: %s\n", col[0].c_str(), col[3].c_str(), c.str().c_str());
        EXPECT_TRUE(c.coverage_ok()) << col[4] << ": " << c.str();
        EXPECT_TRUE(c.shade_ok()) << col[4] << ": " << c.str();
        expect_in_range(scene.desc, r);
        ++rows;
    }
    EXPECT_EQ(rows, 12);
}

TEST_F(Vk, CrossBackendSeedTriangle) {
    std::string path = std::string(SB_SCENES_DIR) + "/seed-triangle.toml";
    if (!std::ifstream(path).good()) GTEST_SKIP() << path << " not written yet";
    for (int size : {512, 2048}) {
        sb::SceneOptions opt;
        opt.width = opt.height = size;
        sb::Scene scene = sb::load_scene(path, opt);
        for (sb_interp interp : kInterps) expect_agree(scene.desc, interp, size, size, "seed-triangle");
    }
}

TEST_F(Vk, CrossBackendSphere) {
    for (int size : {512, 2048}) {
        sbt::OwnedScene s;
        sbt::sphere_scene(s, 3, size, size, 0.4); // 1280 triangles, ambient + diffuse + specular
        for (sb_interp interp : kInterps) expect_agree(s.desc, interp, size, size, "sphere-l3");
    }
}

TEST_F(Vk, CrossBackendDenseMesh) {
    for (int size : {512, 2048}) {
        sbt::OwnedScene s;
        sbt::sphere_scene(s, 6, size, size); // 81920 triangles per sphere
        // A second, overlapping sphere: 163840 triangles, with depth-tested overlaps.
        double model[16];
        const double scale[3] = {0.6, 0.6, 0.6}, rot[3] = {10, 20, 30}, tr[3] = {0.5, -0.3, 0.6};
        sb_mat_model(model, scale, rot, tr);
        s.add_mesh(s.positions[0], s.normals[0], s.indices[0], model);
        ASSERT_GE(s.desc.meshes[0].triangle_count + s.desc.meshes[1].triangle_count, 100000u);
        for (sb_interp interp : kInterps) expect_agree(s.desc, interp, size, size, "dense-2x81920");
    }
}

// Near-plane clipping: coverage agrees, shades finite and in range (SPEC §1).
TEST_F(Vk, NearPlaneClipped) {
    sbt::OwnedScene s;
    sbt::sphere_scene(s, 4, 256, 256);
    // near = 0.5 cuts the sphere at z = 0.8, a rim 50 degrees off axis: inside a 120 degree view.
    const double eye[3] = {0.0, 0.0, 1.3}, target[3] = {0, 0, -1}, light[3] = {0.2, 0.5, 1.0};
    sbt::set_camera(s.desc, eye, target, 120.0, 256, 256, light);
    s.desc.cull = SB_CULL_NONE;
    for (sb_interp interp : kInterps) {
        Frame f = render_both(s.desc, interp, 256, 256);
        size_t clipped = 0;
        for (uint8_t k : f.soft_skip) clipped += (k & SB_SKIP_CLIPPED) != 0;
        EXPECT_GT(clipped, 100u) << "the scene must show near-clipped triangles";
        sbt::Compare c = sbt::compare(f.n, f.vk.shade.data(), f.vk.covered.data(),
                                      f.soft_shade.data(), f.soft_cov.data(), f.soft_skip.data());
        std::printf("  near-clipped %s: %s\n", sb_interp_name(interp), c.str().c_str());
        EXPECT_TRUE(c.coverage_ok()) << c.str();
        EXPECT_TRUE(c.shade_ok()) << c.str(); // on the pixels not skipped
        expect_in_range(s.desc, f.vk);         // everywhere, clipped pixels included
    }
}

// Inside a sphere: every pixel covered, triangles clipped by two viewport planes at each
// image corner. Mesa 22.3's clipper makes NaN noperspective attributes there; the
// shaders redo the interpolation from the triangle (spirv/fallback.glsl).
TEST_F(Vk, ImageCornersClippedTwice) {
    sbt::OwnedScene s;
    sbt::sphere_scene(s, 4, 256, 256);
    // The light behind the far wall, whose outward normals face away from the eye.
    const double eye[3] = {0.0, 0.0, 0.2}, target[3] = {0, 0, -1}, light[3] = {0.2, 0.5, -1.0};
    sbt::set_camera(s.desc, eye, target, 60.0, 256, 256, light);
    s.desc.cull = SB_CULL_NONE;
    for (sb_interp interp : kInterps) {
        Frame f = render_both(s.desc, interp, 256, 256);
        sbt::Compare c = sbt::compare(f.n, f.vk.shade.data(), f.vk.covered.data(),
                                      f.soft_shade.data(), f.soft_cov.data(), f.soft_skip.data());
        std::printf("  inside-sphere %s: %s\n", sb_interp_name(interp), c.str().c_str());
        EXPECT_EQ(c.union_px, 256u * 256u);
        EXPECT_TRUE(c.coverage_ok()) << c.str();
        EXPECT_TRUE(c.shade_ok()) << c.str();
        expect_in_range(s.desc, f.vk);
    }
}

// --normals: unit normals on covered pixels, zeros elsewhere, for every interpolant.
TEST_F(Vk, NormalsOutput) {
    sbt::OwnedScene s;
    sbt::sphere_scene(s, 3, 128, 128);
    for (sb_interp interp : kInterps) {
        sb::vk::Readback r = render_vk(s.desc, interp, 128, 128, true);
        ASSERT_EQ(r.normals.size(), 3u * 128 * 128);
        size_t bad = 0, covered = 0;
        for (size_t i = 0; i < r.covered.size(); ++i) {
            const float *n = &r.normals[3 * i];
            double len = std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]);
            if (r.covered[i]) {
                ++covered;
                if (!(std::fabs(len - 1.0) < 1e-4)) ++bad;
            } else if (len != 0.0) {
                ++bad;
            }
        }
        EXPECT_GT(covered, 1000u);
        EXPECT_EQ(bad, 0u) << sb_interp_name(interp);
    }
}

// Repeated frames reuse the recorded command buffer and give the same image; timings are set.
TEST_F(Vk, RepeatedFramesAndTimings) {
    sbt::OwnedScene s;
    sbt::sphere_scene(s, 3, 256, 256);
    sb::vk::Renderer r(shared_context(), s.desc, SB_INTERP_EA, 256, 256, false);
    EXPECT_EQ(r.triangles(), 1280u);
    sb::vk::Readback a, b;
    r.draw();
    r.read(a);
    for (int i = 0; i < 3; ++i) {
        sb::vk::FrameTiming t = r.draw();
        EXPECT_GT(t.host_ms, 0.0);
        EXPECT_TRUE(std::isfinite(t.gpu_ms));
        EXPECT_GT(t.gpu_ms, 0.0);
        EXPECT_LE(t.gpu_ms, t.host_ms * 1.05 + 0.05);
    }
    r.read(b);
    EXPECT_EQ(a.shade, b.shade);
    EXPECT_EQ(a.covered, b.covered);
}

TEST_F(Vk, BarePipelineCoversLikeTheInterpolants) {
    sbt::OwnedScene s;
    sbt::sphere_scene(s, 3, 128, 128);
    sb::vk::Renderer bare(shared_context(), s.desc, sb::vk::Pipeline::bare, 128, 128, false);
    sb::vk::Readback rb;
    bare.read(rb);
    sb::vk::Readback rp = render_vk(s.desc, SB_INTERP_PHONG, 128, 128);
    EXPECT_EQ(rb.covered, rp.covered);
}

// Bad input: exit code 2.
TEST_F(Vk, ImageOverLimitsIsBadInput) {
    sbt::OwnedScene s;
    sbt::sphere_scene(s, 1, 64, 64);
    try {
        sb::vk::Renderer r(shared_context(), s.desc, SB_INTERP_PHONG, 100000, 64, false);
        FAIL() << "no Failure";
    } catch (const Failure &f) {
        EXPECT_EQ(f.exit_code, 2);
        EXPECT_NE(std::string(f.what()).find("exceeds the device limit"), std::string::npos) << f.what();
    }
    try {
        sb::vk::Renderer r(shared_context(), s.desc, SB_INTERP_PHONG, 0, 64, false);
        FAIL() << "no Failure";
    } catch (const Failure &f) {
        EXPECT_EQ(f.exit_code, 2);
    }
}

TEST_F(Vk, SoftOnlyInterpolantsAreBadInput) {
    sbt::OwnedScene s;
    sbt::sphere_scene(s, 1, 64, 64);
    for (sb_interp interp : {SB_INTERP_EA_DIRECT, SB_INTERP_PHONG_F64}) {
        try {
            sb::vk::Renderer r(shared_context(), s.desc, interp, 64, 64, false);
            FAIL() << "no Failure";
        } catch (const Failure &f) {
            EXPECT_EQ(f.exit_code, 2);
            EXPECT_NE(std::string(f.what()).find("soft-only"), std::string::npos) << f.what();
        }
    }
}

// Fault injection (SB_VK_FAULT): lavapipe cannot lose its device or run out of memory.
namespace {
struct FaultEnv {
    explicit FaultEnv(const char *v) { setenv("SB_VK_FAULT", v, 1); }
    ~FaultEnv() { unsetenv("SB_VK_FAULT"); }
};
} // namespace

TEST_F(Vk, FaultOutOfMemoryImage) {
    FaultEnv env("oom_image");
    auto ctx = sb::vk::create_context({});
    sbt::OwnedScene s;
    sbt::sphere_scene(s, 1, 64, 64);
    try {
        sb::vk::Renderer r(*ctx, s.desc, SB_INTERP_GOURAUD, 64, 64, false);
        FAIL() << "no Failure";
    } catch (const Failure &f) {
        EXPECT_EQ(f.exit_code, 1);
        EXPECT_NE(std::string(f.what()).find("VK_ERROR_OUT_OF_DEVICE_MEMORY"), std::string::npos) << f.what();
        EXPECT_NE(std::string(f.what()).find("image"), std::string::npos) << f.what();
    }
    EXPECT_EQ(sb::vk::validation_messages(*ctx), 0);
}

TEST_F(Vk, FaultOutOfMemoryBuffer) {
    FaultEnv env("oom_buffer");
    auto ctx = sb::vk::create_context({});
    sbt::OwnedScene s;
    sbt::sphere_scene(s, 1, 64, 64);
    try {
        sb::vk::Renderer r(*ctx, s.desc, SB_INTERP_EA, 64, 64, true);
        FAIL() << "no Failure";
    } catch (const Failure &f) {
        EXPECT_EQ(f.exit_code, 1);
        EXPECT_NE(std::string(f.what()).find("out of device memory"), std::string::npos) << f.what();
    }
    EXPECT_EQ(sb::vk::validation_messages(*ctx), 0);
}

TEST_F(Vk, FaultDeviceLost) {
    FaultEnv env("device_lost");
    auto ctx = sb::vk::create_context({});
    sbt::OwnedScene s;
    sbt::sphere_scene(s, 1, 64, 64);
    sb::vk::Renderer r(*ctx, s.desc, SB_INTERP_PHONG, 64, 64, false);
    try {
        r.draw();
        FAIL() << "no Failure";
    } catch (const Failure &f) {
        EXPECT_EQ(f.exit_code, 1);
        EXPECT_NE(std::string(f.what()).find("device lost"), std::string::npos) << f.what();
    }
    // Every later use fails fast with the same cause, and nothing aborts.
    try {
        sb::vk::Readback out;
        r.read(out);
        FAIL() << "no Failure";
    } catch (const Failure &f) {
        EXPECT_EQ(f.exit_code, 1);
        EXPECT_NE(std::string(f.what()).find("lost"), std::string::npos) << f.what();
    }
}

TEST_F(Vk, FaultNoDeviceListsWhatWasSeen) {
    FaultEnv env("no_device");
    try {
        auto ctx = sb::vk::create_context({});
        FAIL() << "no Failure";
    } catch (const Failure &f) {
        EXPECT_EQ(f.exit_code, 1);
        EXPECT_NE(std::string(f.what()).find("no lavapipe"), std::string::npos) << f.what();
    }
}

TEST_F(Vk, UnknownDeviceListsWhatWasSeen) {
    sb::vk::DeviceOptions o;
    o.lavapipe = false;
    o.device = "no-such-gpu";
    try {
        auto ctx = sb::vk::create_context(o);
        FAIL() << "no Failure";
    } catch (const Failure &f) {
        EXPECT_EQ(f.exit_code, 1);
        std::string m = f.what();
        EXPECT_NE(m.find("saw: [0]"), std::string::npos) << m;
        EXPECT_NE(m.find("llvmpipe"), std::string::npos) << m;
    }
}

TEST_F(Vk, VulkanBackendByIndexAndName) {
    sb::vk::DeviceOptions o;
    o.lavapipe = false;
    o.device = "llvmpipe";
    auto by_name = sb::vk::create_context(o);
    EXPECT_EQ(sb::vk::device_info(*by_name).driver_id, uint32_t(VK_DRIVER_ID_MESA_LLVMPIPE));
    o.device = std::to_string(sb::vk::device_info(*by_name).index);
    auto by_index = sb::vk::create_context(o);
    EXPECT_EQ(sb::vk::device_info(*by_index).name, sb::vk::device_info(*by_name).name);
}

// The messenger counts validation errors and warnings, and lets performance hints pass.
TEST_F(Vk, ValidationMessengerCounts) {
    sb::vk::DeviceOptions o;
    o.validation = true;
    auto ctx = sb::vk::create_context(o);
    ASSERT_TRUE(sb::vk::validation_enabled(*ctx));
    EXPECT_EQ(sb::vk::validation_messages(*ctx), 0);
    sb::vk::emit_debug_message(*ctx, VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT,
                               VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT);
    EXPECT_EQ(sb::vk::validation_messages(*ctx), 0);
    sb::vk::emit_debug_message(*ctx, VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT,
                               VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT);
    sb::vk::emit_debug_message(*ctx, VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT,
                               VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT);
    EXPECT_EQ(sb::vk::validation_messages(*ctx), 2);
}

// Near-opposite vertex normals: the Phong rule's exact fallback is compiled in (the
// EXACT_FALLBACK specialization), pixels agree where the soft path does not skip them,
// and every pixel stays finite and in range.
TEST_F(Vk, NearOppositeNormals) {
    sbt::OwnedScene s;
    // Screen pixels, y down, CCW on screen; n0 and n1 opposite: the lerp vanishes at the
    // midpoint of edge 0-1 (x = 32 exactly, a pixel-centre column is at 31.5 / 32.5).
    s.add_mesh({8, 8, 0.5, 32, 56, 0.5, 56, 8, 0.5}, {1, 0, 0, -1, 0, 0, 0, 0, 1}, {0, 1, 2});
    s.positions[0] = {8, 8, 0.5, 56, 8, 0.5, 32, 56, 0.5}; // V0, V1 opposite, along the top
    s.indices[0] = {0, 2, 1};
    s.refresh();
    s.desc.camera.kind = SB_CAMERA_SCREEN;
    sb_mat_identity(s.desc.camera.view);
    sb_mat_identity(s.desc.camera.proj);
    double l[3] = {0.3, 0.2, 1.0};
    sbt::normalize3(l);
    std::memcpy(s.desc.light_eye, l, sizeof l);
    double hv[3] = {l[0], l[1], l[2] + 1};
    sbt::normalize3(hv);
    std::memcpy(s.desc.half_eye, hv, sizeof hv);
    s.desc.material = {0.1, 0.8, 0.3, 16};
    s.desc.cull = SB_CULL_NONE;
    for (sb_interp interp : kInterps) {
        Frame f = render_both(s.desc, interp, 64, 64);
        sbt::Compare c = sbt::compare(f.n, f.vk.shade.data(), f.vk.covered.data(),
                                      f.soft_shade.data(), f.soft_cov.data(), f.soft_skip.data());
        std::printf("  near-opposite %s: %s\n", sb_interp_name(interp), c.str().c_str());
        EXPECT_GT(c.both_px, 500u);
        EXPECT_TRUE(c.coverage_ok()) << c.str();
        EXPECT_TRUE(c.shade_ok()) << c.str();
        expect_in_range(s.desc, f.vk);
    }
}
