// The fast soft path (issue 8): both span-kernel builds against the float64 definitions
// on long spans, the dispatch, and the image's independence of the thread count.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "kernel_support.hpp"
#include "test_support.hpp"

namespace {

using sbt::kKernels;
using sbt::runnable;

sb_scene light_scene(double kd, double ks, double shininess) { return sbt::light_scene(0.0, kd, ks, shininess); }

// Unit a, and b at angle theta from it in a plane tilted against the light.
void endpoints(double theta, double a[3], double b[3]) {
    double u[3] = {0.0, 0.6, 0.8}, v[3] = {1.0, 0.0, 0.0};
    for (int i = 0; i < 3; ++i) {
        a[i] = u[i];
        b[i] = std::cos(theta) * u[i] + std::sin(theta) * v[i];
    }
}

// Worst |shade - shade(slerp)| over one span of `width` px run by kernel k.
double ea_span_error(const sb_span_kernels *k, const sb_scene &sc, double theta, int width) {
    double a[3], b[3];
    endpoints(theta, a, b);
    float af[3], bf[3];
    double ad[3], bd[3];
    for (int i = 0; i < 3; ++i) {
        af[i] = float(a[i]);
        bf[i] = float(b[i]);
        ad[i] = af[i]; // the definition on the kernel's float inputs
        bd[i] = bf[i];
    }
    sb_light_f lt;
    sb_light_setup(&sc, &lt);
    std::vector<float> shade(width), depth(width, 1.0f);
    double xl = 0.25, xr = width - 0.25;
    sb_ea_row row = {{af[0], af[1], af[2]},
                     {bf[0], bf[1], bf[2]},
                     xl,
                     xr,
                     {depth.data(), shade.data(), nullptr, nullptr, 0, width, 0.5f, 0.0f, 0}};
    k->ea(&lt, &row, 1);
    double worst = 0;
    for (int i = 0; i < width; ++i) {
        double n[3];
        sb_slerp_ref(ad, bd, (i + 0.5 - xl) / (xr - xl), n);
        worst = std::max(worst, std::fabs(shade[i] - sb_shade_ref(&sc, n)));
    }
    return worst;
}

} // namespace

TEST(Simd, LevelIsOneOfTheBuildsAndScalarIsForcedByTheEnvironment) {
    std::string level = sb_soft_simd_level();
    EXPECT_TRUE(level == "avx2" || level == "scalar") << level;
    const char *env = std::getenv("SB_SIMD");
    if (env && std::string(env) == "scalar") EXPECT_EQ(level, "scalar");
    else EXPECT_EQ(level, runnable(&sb_span_kernels_avx2) ? "avx2" : "scalar");
}

TEST(Simd, EaKernelsWithin1e4OfSlerpOnSpansUpTo16384Px) {
    const double angles[] = {0.0, 1e-7, 1e-4, 0.01, 0.5, 1.0, 2.0, 3.0, 179.0 * M_PI / 180.0};
    const int widths[] = {1, 3, 8, 9, 17, 64, 65, 1000, 1025, 4096, 16384};
    for (const sb_span_kernels *k : kKernels) {
        if (!runnable(k)) continue;
        for (int spec = 0; spec < 2; ++spec) {
            sb_scene sc = spec ? light_scene(0.7, 0.5, 20.0) : light_scene(1.0, 0.0, 32.0);
            for (double th : angles)
                for (int w : widths)
                    EXPECT_LE(ea_span_error(k, sc, th, w), 1e-4)
                        << k->name << " theta " << th << " width " << w << " spec " << spec;
        }
    }
}

TEST(Simd, EaKernelsWriteOnlyTheirSpanAndTestDepth) {
    for (const sb_span_kernels *k : kKernels) {
        if (!runnable(k)) continue;
        sb_scene sc = light_scene(1.0, 0.0, 32.0);
        sb_light_f lt;
        sb_light_setup(&sc, &lt);
        float a[3] = {0, 0.6f, 0.8f}, b[3] = {0.8f, 0.6f, 0};
        std::vector<float> shade(40, -7.0f), depth(40, 1.0f);
        depth[10] = 0.25f; // nearer than the span: keeps its value
        sb_ea_row row = {{a[0], a[1], a[2]},
                         {b[0], b[1], b[2]},
                         3.0,
                         21.0,
                         {depth.data(), shade.data(), nullptr, nullptr, 3, 21, 0.5f, 0.0f, 0}};
        k->ea(&lt, &row, 1);
        for (int i = 0; i < 40; ++i) {
            bool inside = i >= 3 && i < 21 && i != 10;
            EXPECT_EQ(shade[i] != -7.0f, inside) << k->name << " pixel " << i;
        }
        EXPECT_EQ(depth[10], 0.25f);
    }
}

TEST(Simd, EaSpanDoesNotDependOnTheSpansBatchedWithIt) {
    // The kernel sets up 8 spans at once, one per lane; each span's pixels must be the
    // same bits whether it runs alone or in any batch (thread-count independence).
    sb_scene sc = light_scene(0.8, 0.4, 16.0);
    sb_light_f lt;
    sb_light_setup(&sc, &lt);
    const int W = 300;
    for (const sb_span_kernels *k : kKernels) {
        if (!runnable(k)) continue;
        std::vector<float> alone(8 * W, 0.0f), batched(8 * W, 0.0f), depth(8 * W, 1.0f);
        sb_ea_row rows[8];
        for (int r = 0; r < 8; ++r) {
            double a[3], b[3];
            endpoints(0.3 * r + 1e-7, a, b);
            for (int q = 0; q < 3; ++q) {
                rows[r].a[q] = float(a[q]);
                rows[r].b[q] = float(b[q]);
            }
            rows[r].xl = 2.0 + r;
            rows[r].xr = 2.0 + r + 37.0 * (r + 1);
            int i1 = std::min(W, int(rows[r].xr));
            rows[r].o = {depth.data() + r * W, batched.data() + r * W, nullptr, nullptr, 2 + r, i1, 0.5f, 0.0f, 0};
        }
        k->ea(&lt, rows, 8);
        std::fill(depth.begin(), depth.end(), 1.0f);
        for (int r = 0; r < 8; ++r) {
            sb_ea_row one = rows[r];
            one.o.shade = alone.data() + r * W;
            k->ea(&lt, &one, 1);
        }
        EXPECT_EQ(std::memcmp(alone.data(), batched.data(), alone.size() * sizeof(float)), 0) << k->name;
    }
}

namespace {
std::string sphere_toml(int level, double ks, const char *eye = "[0.0, 0.0, 3.0]") {
    return "name = \"sphere\"\n[camera]\neye = " + std::string(eye) +
           "\ntarget = [0.0, 0.0, 0.0]\n"
           "fovy_deg = 41.0\n[light]\ndirection = [0.3, 0.4, 1.0]\n[material]\nkd = 0.8\nks = " +
           std::to_string(ks) + "\n[[mesh]]\ngenerator = \"icosphere\"\nlevel = " + std::to_string(level) + "\n";
}

// One frame of sc. With `before`, the context first renders that scene's frame on one
// thread, so that whatever the frame of sc does not write itself holds the other scene's
// values.
std::vector<float> render_raw(const sb::Scene &sc, sb_interp ip, int w, int h, int threads, unsigned flags,
                              const sb::Scene *before = nullptr) {
    sb_soft *ctx = sb_soft_create();
    if (before) {
        sb_soft_set_threads(ctx, 1);
        EXPECT_EQ(sb_soft_render(ctx, &before->desc, ip, w, h, flags), SB_OK);
    }
    sb_soft_set_threads(ctx, threads);
    EXPECT_EQ(sb_soft_render(ctx, &sc.desc, ip, w, h, flags), SB_OK);
    sb_soft_frame f;
    sb_soft_get_frame(ctx, &f);
    size_t n = size_t(w) * h;
    std::vector<float> out(f.shade, f.shade + n);
    out.insert(out.end(), f.depth, f.depth + n);
    if (f.normals) out.insert(out.end(), f.normals, f.normals + 3 * n);
    if (f.skip)
        for (size_t i = 0; i < n; ++i) out.push_back(f.skip[i]);
    sb_soft_destroy(ctx);
    return out;
}
} // namespace

TEST(Threads, ImageIsBitIdenticalForEveryThreadCount) {
    // Level 3 (642 vertices) has its vertices transformed on one thread; level 5 (10,242)
    // has them split among the threads too (clip.c, SB_VERT_SPLIT_MIN). The threaded
    // renders come after a frame of another camera in the same context, so a vertex or
    // pixel that a thread count leaves unwritten keeps that frame's value and shows.
    for (int level : {3, 5})
        for (double ks : {0.0, 0.4}) {
            sb::Scene sc = sbt::scene_from_text(sphere_toml(level, ks), 301, 517);
            sb::Scene other = sbt::scene_from_text(sphere_toml(level, ks, "[0.4, 1.1, 2.6]"), 301, 517);
            for (sb_interp ip : {SB_INTERP_GOURAUD, SB_INTERP_PHONG, SB_INTERP_EA, SB_INTERP_EA_DIRECT,
                                 SB_INTERP_TAYLOR, SB_INTERP_QUADRATIC, SB_INTERP_TAYLOR_F64, SB_INTERP_QUADRATIC_F64})
                for (unsigned flags : {0u, unsigned(SB_SOFT_SKIP | SB_SOFT_NORMALS)}) {
                    std::vector<float> one = render_raw(sc, ip, 301, 517, 1, flags);
                    for (int t : {2, 3, 7}) {
                        std::vector<float> many = render_raw(sc, ip, 301, 517, t, flags, &other);
                        ASSERT_EQ(one.size(), many.size());
                        EXPECT_EQ(std::memcmp(one.data(), many.data(), one.size() * sizeof(float)), 0)
                            << sb_interp_name(ip) << " level " << level << " threads " << t << " flags " << flags
                            << " ks " << ks;
                    }
                }
        }
}

TEST(Threads, ClippedLargeMeshIsBitIdenticalForEveryThreadCount) {
    // A mesh of 8192 triangles or more has them culled among the threads, and the ones to
    // clip clipped afterwards on the calling thread in file order (clip.c, split_triangles):
    // the clip-made vertices and triangles must come out in the same order as on one
    // thread. Level 6 (81,920 triangles) with the near plane cutting a cap off the sphere
    // (a ring of clipped triangles round a hole).
    std::string toml = sphere_toml(6, 0.4, "[0.1, 0.05, 3.0]");
    toml.replace(toml.find("fovy_deg"), 0, "near = 2.1\n");
    const int w = 333, h = 250;
    sb::Scene sc = sbt::scene_from_text(toml, w, h);
    for (sb_interp ip : {SB_INTERP_GOURAUD, SB_INTERP_PHONG, SB_INTERP_EA}) {
        std::vector<float> one = render_raw(sc, ip, w, h, 1, SB_SOFT_SKIP | SB_SOFT_NORMALS);
        size_t clipped = 0, n = size_t(w) * h;
        for (size_t i = 0; i < n; ++i) clipped += (unsigned(one[one.size() - n + i]) & SB_SKIP_CLIPPED) != 0;
        EXPECT_GT(clipped, 300u) << "pixels drawn by clipped triangles";
        for (int t : {2, 3}) {
            std::vector<float> many = render_raw(sc, ip, w, h, t, SB_SOFT_SKIP | SB_SOFT_NORMALS);
            ASSERT_EQ(one.size(), many.size());
            EXPECT_EQ(std::memcmp(one.data(), many.data(), one.size() * sizeof(float)), 0)
                << sb_interp_name(ip) << " threads " << t;
        }
    }
}

TEST(Threads, EaEdgeCacheDoesNotChangeTheImage) {
    // The rasterizer's EA edge cache shares an edge's setup and recurrence state between the
    // two triangles that have it and between a triangle's row blocks (raster.c). With it off,
    // every triangle sets its edges up afresh in every block: the same bits must come out.
    // Level 6 at 640 px has 81,920 triangles of 1-3 px, whose edges all have neighbours and
    // many collide in the direct-mapped cache; level 1 at 1031 px has edges of hundreds of
    // rows, whose anchors a neighbour re-enters from the anchor state the first one kept.
    struct Case {
        int level, w, h;
    };
    for (Case c : {Case{6, 640, 640}, Case{1, 1031, 1031}}) {
        sb::Scene sc = sbt::scene_from_text(sphere_toml(c.level, 0.4), c.w, c.h);
        for (sb_interp ip : {SB_INTERP_EA, SB_INTERP_EA_DIRECT})
            for (int t : {1, 2}) {
                std::vector<float> img[2];
                for (int on : {0, 1}) {
                    sb_soft *ctx = sb_soft_create();
                    sb_soft_set_threads(ctx, t);
                    sb_soft_set_ea_cache(ctx, on);
                    for (int frame = 0; frame < 2; ++frame) // the second frame meets the first's entries
                        ASSERT_EQ(sb_soft_render(ctx, &sc.desc, ip, c.w, c.h, SB_SOFT_NORMALS), SB_OK);
                    sb_soft_frame f;
                    sb_soft_get_frame(ctx, &f);
                    size_t n = size_t(c.w) * c.h;
                    img[on].assign(f.shade, f.shade + n);
                    img[on].insert(img[on].end(), f.normals, f.normals + 3 * n);
                    sb_soft_destroy(ctx);
                }
                size_t differ = 0;
                for (size_t i = 0; i < img[0].size(); ++i)
                    differ += std::memcmp(&img[0][i], &img[1][i], sizeof(float)) != 0;
                EXPECT_EQ(differ, 0u) << sb_interp_name(ip) << " level " << c.level << " threads " << t;
            }
    }
}

TEST(Threads, FlagsDoNotChangeTheShade) {
    // The skip mask and normals are written by the same kernels: the shade stays the same.
    sb::Scene sc = sbt::scene_from_text(sphere_toml(2, 0.4), 256, 256);
    for (sb_interp ip : {SB_INTERP_GOURAUD, SB_INTERP_PHONG, SB_INTERP_EA, SB_INTERP_TAYLOR, SB_INTERP_QUADRATIC}) {
        std::vector<float> plain = render_raw(sc, ip, 256, 256, 2, 0);
        std::vector<float> flagged = render_raw(sc, ip, 256, 256, 2, SB_SOFT_SKIP | SB_SOFT_NORMALS);
        EXPECT_EQ(std::memcmp(plain.data(), flagged.data(), 2 * 256 * 256 * sizeof(float)), 0) << sb_interp_name(ip);
    }
}

TEST(PhongPack, AgreesWithTheSpanPathAndTheDoubleReference) {
    // phong's packed path (issue 15; raster.c tri_phong_pack, span_phong.h k_phong_tri) shades
    // a small triangle's rows 8 pixels at a time from its channels' planes; the span path sets
    // each row up in double. Both approximate phong-f64 in float. The packed path must give
    // the span path's coverage, depth and skip mask bit for bit, shades within the span
    // path's own error of phong-f64 (times 2, plus 2e-7 absolute), normals within 1e-6, and
    // it must have run: more than 2% of the shades differ in their bits (where both paths
    // round alike they agree; at level 6, 46% differ). Level 6 at 640 px has triangles of
    // 1-3 px, level 5 at 1031 px of about 60 (rows of up to 16 px, packs of more than 64
    // lanes); shininess 100 amplifies N.H's roundings 100x.
    struct Case {
        int level, w;
        double shininess;
    };
    for (Case c : {Case{6, 640, 32.0}, Case{5, 1031, 100.0}, Case{6, 640, 100.0}}) {
        std::string toml = sphere_toml(c.level, 0.6) + "";
        toml.insert(toml.find("[[mesh]]"), "shininess = " + std::to_string(c.shininess) + "\n");
        sb::Scene sc = sbt::scene_from_text(toml, c.w, c.w);
        size_t n = size_t(c.w) * c.w;
        for (int t : {1, 2}) {
            std::vector<float> img[3]; // span path, packed path, phong-f64
            for (int k = 0; k < 3; ++k) {
                sb_soft *ctx = sb_soft_create();
                sb_soft_set_threads(ctx, t);
                sb_soft_set_phong_pack(ctx, k == 1);
                ASSERT_EQ(sb_soft_render(ctx, &sc.desc, k == 2 ? SB_INTERP_PHONG_F64 : SB_INTERP_PHONG, c.w, c.w,
                                         SB_SOFT_SKIP | SB_SOFT_NORMALS),
                          SB_OK);
                sb_soft_frame f;
                sb_soft_get_frame(ctx, &f);
                img[k].assign(f.shade, f.shade + n);
                img[k].insert(img[k].end(), f.depth, f.depth + n);
                img[k].insert(img[k].end(), f.normals, f.normals + 3 * n);
                for (size_t i = 0; i < n; ++i) img[k].push_back(f.skip[i]);
                sb_soft_destroy(ctx);
            }
            std::string what = "level " + std::to_string(c.level) + " shininess " + std::to_string(c.shininess) +
                               " threads " + std::to_string(t);
            EXPECT_EQ(std::memcmp(img[0].data() + n, img[1].data() + n, n * sizeof(float)), 0) << "depth, " << what;
            EXPECT_EQ(std::memcmp(img[0].data() + 5 * n, img[1].data() + 5 * n, n * sizeof(float)), 0)
                << "skip mask, " << what;
            double err_span = 0, err_pack = 0, dn = 0;
            size_t differ = 0, covered = 0;
            for (size_t i = 0; i < n; ++i) {
                if (!(img[0][n + i] < 1.0f)) continue;
                ++covered;
                differ += std::memcmp(&img[0][i], &img[1][i], sizeof(float)) != 0;
                err_span = std::max(err_span, std::fabs(double(img[0][i]) - img[2][i]));
                err_pack = std::max(err_pack, std::fabs(double(img[1][i]) - img[2][i]));
                for (int q = 0; q < 3; ++q)
                    dn = std::max(dn, std::fabs(double(img[0][2 * n + 3 * i + q]) - img[1][2 * n + 3 * i + q]));
            }
            std::printf("  %s: %zu px, %zu differ; max |shade - phong-f64| span %.3g, packed %.3g; normals %.3g\n",
                        what.c_str(), covered, differ, err_span, err_pack, dn);
            EXPECT_GT(differ, covered / 50) << "the packed path did not run, " << what;
            EXPECT_LE(err_pack, 2.0 * err_span + 2e-7) << what;
            EXPECT_LE(dn, 1e-6) << what;
        }
    }
}

namespace {
// The shade of one frame of a one-triangle screen-space scene, with phong's packed path on
// or off.
std::vector<float> phong_triangle(const std::string &verts, const std::string &normals, double nz_light, bool pack) {
    const int W = 24, H = 24;
    const std::string text = "cull = \"none\"\n[camera]\nkind = \"screen\"\n[light]\ndirection = [0.2, 0.1, " +
                             std::to_string(nz_light) +
                             "]\n[material]\nkd = 0.7\nks = 0.5\nshininess = 20.0\n[[mesh]]\nvertices = " + verts +
                             "\nnormals = " + normals + "\ntriangles = [[0,1,2]]\n";
    sb::Scene sc = sbt::scene_from_text(text, W, H);
    sb_soft *ctx = sb_soft_create();
    sb_soft_set_threads(ctx, 1);
    sb_soft_set_phong_pack(ctx, pack);
    EXPECT_EQ(sb_soft_render(ctx, &sc.desc, SB_INTERP_PHONG, W, H, 0), SB_OK);
    sb_soft_frame f;
    sb_soft_get_frame(ctx, &f);
    std::vector<float> out(f.shade, f.shade + size_t(W) * H);
    sb_soft_destroy(ctx);
    return out;
}
size_t bits_differ(const std::vector<float> &a, const std::vector<float> &b) {
    size_t d = 0;
    for (size_t i = 0; i < a.size(); ++i) d += std::memcmp(&a[i], &b[i], sizeof(float)) != 0;
    return d;
}
} // namespace

TEST(PhongPack, TakesOnlyTheTrianglesItShadesAsWell) {
    // Which path a triangle takes shows in the bits: where it takes the span path, the image
    // is the same with the packed path off. A triangle 12 px wide whose three normals lean
    // 0.52 rad from z at 120 degrees from each other (n_z = 0.6 at every vertex) changes each
    // channel by less than 1 over its box: the packed path takes it (the control: the bits
    // differ). With n_z = 0.48 the vertex normals lie more than 60 degrees from their sum, so
    // |n| could fall below 1/2: the span path takes it, though the channels' bound (0.99)
    // still holds. A sliver 16 px long and under 1/10 px thick whose normals turn 68 degrees
    // across it has channel steps of tens per px: the span path takes it (the packed path,
    // made to take it, shades its three pixels up to 1e-6 off the span path's).
    const std::string tri = "[[16.5,10.5,0.5],[4.5,3.5,0.5],[4.5,17.5,0.5]]";
    auto leaning = [](double nz) {
        double r = std::sqrt(1.0 - nz * nz);
        char b[200];
        std::snprintf(b, sizeof b, "[[%.9f,0,%.9f],[%.9f,%.9f,%.9f],[%.9f,%.9f,%.9f]]", r, nz, -0.5 * r,
                      0.8660254038 * r, nz, -0.5 * r, -0.8660254038 * r, nz);
        return std::string(b);
    };
    EXPECT_GT(bits_differ(phong_triangle(tri, leaning(0.6), 1.0, true), phong_triangle(tri, leaning(0.6), 1.0, false)),
              0u)
        << "the control: this triangle must take the packed path";
    EXPECT_EQ(
        bits_differ(phong_triangle(tri, leaning(0.48), 1.0, true), phong_triangle(tri, leaning(0.48), 1.0, false)), 0u)
        << "vertex normals more than 60 degrees from their sum took the packed path";
    const std::string sliver = "[[0.5,10.49,0.5],[16.5,18.49,0.5],[8.3,14.41,0.5]]";
    const std::string turn = "[[-0.3,0.6,1.0],[-0.2,0.5,1.0],[0.3,-0.6,1.0]]";
    std::vector<float> on = phong_triangle(sliver, turn, 1.0, true), off = phong_triangle(sliver, turn, 1.0, false);
    size_t covered = 0;
    for (float s : off) covered += s != 0.0f;
    EXPECT_GE(covered, 3u) << "the sliver covers pixel centres";
    EXPECT_EQ(bits_differ(on, off), 0u) << "a sliver with steep channels took the packed path";
}
