// The EA rule written once (issue 14): the span kernel's variants of its one per-pixel loop
// (pipelines/soft/span_ea.h: the timed path of short spans, long spans with renewed
// phases, the general path with normals and the skip mask) give the same bits where they
// cover the same pixels, on both kernel builds.
#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "kernel_support.hpp"
#include "test_support.hpp"

namespace {

using sbt::kKernels;
using sbt::runnable;

sb_scene lit(double ka, double kd, double ks) { return sbt::light_scene(ka, kd, ks, 24.0); }

// One span's buffers: depth, shade, normals, skip for pixels [0, kWidth).
constexpr int kWidth = 2100, kI0 = 3, kShort = 1000, kLong = 2000;
struct Buffers {
    std::vector<float> depth = std::vector<float>(kWidth, 1.0f), shade = std::vector<float>(kWidth, -7.0f),
                       normals = std::vector<float>(3 * kWidth, -7.0f);
    std::vector<uint8_t> skip = std::vector<uint8_t>(kWidth, 0);
};

sb_ea_row row(const float a[3], const float b[3], Buffers &buf, int pixels, bool slow) {
    sb_ea_row r = {{a[0], a[1], a[2], 0.0f},
                   {b[0], b[1], b[2], 0.0f},
                   0.25,
                   kLong + 40.25,
                   {buf.depth.data(), buf.shade.data(), slow ? buf.normals.data() : nullptr,
                    slow ? buf.skip.data() : nullptr, kI0, kI0 + pixels, 0.5f, 1e-5f, 0}};
    return r;
}

bool same_bits(const float *x, const float *y, int n) { return std::memcmp(x, y, n * sizeof(float)) == 0; }

TEST(EaRule, TimedLongAndGeneralPathsGiveTheSameBits) {
    // Same span geometry (xl, xr: the same step and phases) in four rows that take the four
    // paths: short timed (<= 1024 px), long timed (phases renewed at 1024 px), and both of
    // them with normals and the skip mask. theta 1e-7 is the lerp.
    const double angles[] = {1e-7, 1e-3, 0.5, 2.0, 3.0};
    const double light[][3] = {{0.0, 1.0, 0.0}, {0.0, 0.0, 0.6}, {0.1, 0.7, 0.5}, {0.2, 0.0, 0.0}};
    int checked = 0;
    for (const sb_span_kernels *k : kKernels) {
        if (!runnable(k)) continue;
        for (const auto &m : light) {
            sb_scene sc = lit(m[0], m[1], m[2]);
            sb_light_f lt;
            sb_light_setup(&sc, &lt);
            for (double th : angles) {
                float a[3] = {0.0f, 0.6f, 0.8f};
                float b[3] = {float(std::sin(th)), float(0.6 * std::cos(th)), float(0.8 * std::cos(th))};
                Buffers bs, bl, gs, gl;
                sb_ea_row rows[4] = {row(a, b, bs, kShort, false), row(a, b, bl, kLong, false),
                                     row(a, b, gs, kShort, true), row(a, b, gl, kLong, true)};
                k->ea(&lt, rows, 4);
                SCOPED_TRACE(::testing::Message()
                             << k->name << " theta " << th << " ka kd ks " << m[0] << " " << m[1] << " " << m[2]);
                const float *s = bs.shade.data() + kI0;
                EXPECT_TRUE(same_bits(s, bl.shade.data() + kI0, kShort)) << "long vs short";
                EXPECT_TRUE(same_bits(s, gs.shade.data() + kI0, kShort)) << "general vs timed";
                EXPECT_TRUE(same_bits(bl.shade.data() + kI0, gl.shade.data() + kI0, kLong)) << "general long";
                EXPECT_TRUE(same_bits(gs.normals.data() + 3 * kI0, gl.normals.data() + 3 * kI0, 3 * kShort))
                    << "normals, long vs short";
                EXPECT_TRUE(same_bits(bs.depth.data(), gs.depth.data(), kWidth)) << "depth";
                for (int i = kI0; i < kI0 + kShort; ++i) ASSERT_TRUE(std::isfinite(s[i - kI0])) << i;
                ++checked;
            }
        }
    }
    EXPECT_GE(checked, 20); // at least the portable build ran every case
}

} // namespace

// ---------------------------------------------------------------------------------------
// One name, three values (issue 14): the lerp thresholds of the double references, the
// float32 span kernel and the GLSL shaders (README.md, "The contract", says why each).

#include "../../spirv/shared.h" // SB_LERP_THETA_GLSL

namespace {

// max over t of |lerp(a, b, t) - slerp(a, b, t)| (Euclidean) for unit a, b at angle theta, in double;
// the slerp by the sin form of the shared unit (sb_slerp_eval), forced below its own
// threshold.
double lerp_error(double theta) {
    const double a[3] = {0.0, 0.6, 0.8};
    const double b[3] = {std::sin(theta), 0.6 * std::cos(theta), 0.8 * std::cos(theta)};
    sb_slerp_d sin_form = {theta, 1.0 / std::sin(theta), SB_SLERP_SIN, 0};
    double worst = 0;
    for (int k = 0; k <= 1024; ++k) {
        double t = k / 1024.0, s[3], d2 = 0;
        sb_slerp_eval(&sin_form, a, b, t, s);
        for (int q = 0; q < 3; ++q) d2 += ((1 - t) * a[q] + t * b[q] - s[q]) * ((1 - t) * a[q] + t * b[q] - s[q]);
        worst = std::fmax(worst, std::sqrt(d2));
    }
    return worst;
}

TEST(EaRule, BelowEachLerpThresholdTheLerpIsWithinThatBackendsBudget) {
    struct Case {
        const char *who;
        double theta, budget;
    } cases[] = {
        {"double references, SB_LERP_THETA_F64", SB_LERP_THETA_F64, 0x1p-53},             // double rounding
        {"float32 span kernel, SB_LERP_THETA_SPAN_F32", SB_LERP_THETA_SPAN_F32, 0x1p-24}, // float32 rounding
        {"GLSL shaders, SB_LERP_THETA_GLSL", SB_LERP_THETA_GLSL, 2e-3}, // SPEC §3 cross-backend tolerance
    };
    for (const Case &c : cases) {
        // The lerp's error is 1 - cos(theta/2) (at t = 1/2), about theta^2/8.
        double bound = 1.0 - std::cos(0.5 * c.theta);
        EXPECT_LE(bound, c.budget) << c.who;
        double measured = lerp_error(c.theta * (1.0 - 1e-6));
        if (bound > 1e-14) EXPECT_NEAR(measured, bound, 0.01 * bound) << c.who; // above double noise
        else EXPECT_LE(measured, 4 * 0x1p-53) << c.who;                         // noise only
    }
    // Each float path lerps over a wider range than the more precise one beside it, never
    // a narrower: where the more precise path still lerps, all of them do.
    EXPECT_LT(SB_LERP_THETA_F64, double(SB_LERP_THETA_SPAN_F32));
    EXPECT_LT(double(SB_LERP_THETA_SPAN_F32), SB_LERP_THETA_GLSL);
}

TEST(EaRule, TheDoubleSlerpSwitchesAtItsThreshold) {
    const double a[3] = {0.0, 0.6, 0.8};
    for (double f : {0.999, 1.001}) {
        double th = SB_LERP_THETA_F64 * f;
        const double b[3] = {std::sin(th), 0.6 * std::cos(th), 0.8 * std::cos(th)};
        sb_slerp_d s;
        sb_slerp_prepare(a, b, &s);
        EXPECT_EQ(s.mode, f < 1 ? SB_SLERP_LERP : SB_SLERP_SIN) << th;
    }
}

// The float32 kernel and the double edge recurrence against the double reference on both
// sides of both C-path thresholds (1e-9, where the double paths switch, and 1e-6, where the
// kernel does): between them the kernel lerps while the references slerp.
TEST(EaRule, TheCPathAgreesWithTheDoubleReferenceAcrossItsThresholds) {
    sb_scene sc = lit(0.05, 0.9, 0.0);
    const double f64 = SB_LERP_THETA_F64, f32 = SB_LERP_THETA_SPAN_F32;
    const double angles[] = {0.5 * f64, 0.99 * f64, 1.01 * f64, 30 * f64, 0.99 * f32, 1.01 * f32, 30 * f32, 1e-3};
    const int n = 4096;
    std::vector<double> ks(n), kn(3 * n), es(n), en(3 * n), xs(n), xn(3 * n);
    for (double th : angles) {
        float a[3] = {0.0f, 0.6f, 0.8f};
        float b[3] = {float(std::sin(th)), float(0.6 * std::cos(th)), float(0.8 * std::cos(th))};
        ASSERT_GE(sb_soft_ea_probe(&sc, SB_EA_PROBE_KERNEL_F32, a, b, n, ks.data(), kn.data()), 0);
        ASSERT_GE(sb_soft_ea_probe(&sc, SB_EA_PROBE_EDGE_F64, a, b, n, es.data(), en.data()), 0);
        ASSERT_GE(sb_soft_ea_probe(&sc, SB_EA_PROBE_EXACT, a, b, n, xs.data(), xn.data()), 0);
        double kernel = 0, edge = 0;
        for (int i = 0; i < n; ++i) {
            kernel = std::fmax(kernel, std::fabs(ks[i] - xs[i]));
            edge = std::fmax(edge, std::fabs(es[i] - xs[i]));
            for (int q = 0; q < 3; ++q) {
                kernel = std::fmax(kernel, std::fabs(kn[3 * i + q] - xn[3 * i + q]));
                edge = std::fmax(edge, std::fabs(en[3 * i + q] - xn[3 * i + q]));
            }
        }
        // float32 rounding of the recurrence (measured 2.2e-7 at most here), two orders under
        // SPEC §3's 1e-4 and with no step at either threshold
        EXPECT_LE(kernel, 1e-6) << "float32 kernel, theta " << th;
        EXPECT_LE(edge, 1e-14) << "double edge recurrence, theta " << th;
    }
}

} // namespace

namespace {

// EA's spans wait in a queue of SB_EA_BATCH rows that spans of several triangles share
// (raster.c), and its kernel draws a row beyond pi - 1e-3 by the general path, not the timed
// loop. A row of a later triangle on the same image row must still be drawn after it: the
// depth test LESS gives equal depths to the earlier triangle (SPEC §1).
TEST(EaRule, QueuedSpansKeepTheirDrawingOrderAcrossTriangles) {
    // Triangle A (rows 10..13): left edge normal n1, right vertex n2 nearly opposite, so
    // rows 11 and 12 span n1 -> n2 (theta = pi - 1e-4: the nearest endpoint, general path)
    // and rows 10 and 13 are n1 throughout. Triangle B, drawn after it at the same depth,
    // covers it; its rows share A's queue.
    const std::string head = "cull = \"none\"\n[camera]\nkind = \"screen\"\n[light]\ndirection = [1, 0, 1]\n"
                             "[material]\nka = 0.1\nkd = 0.8\nks = 0.0\n[[mesh]]\n";
    const std::string a = "[4, 10, 0.5], [4, 14, 0.5], [40, 12, 0.5]";
    const std::string na = "[1, 0, 0], [1, 0, 0], [-0.999999995, 0.0001, 0]";
    const std::string b = "[0, 9, 0.5], [0, 16, 0.5], [48, 12.5, 0.5]";
    const std::string nb = "[0, 0, 1], [0, 0, 1], [0, 0, 1]";
    std::string only_a = head + "vertices = [" + a + "]\nnormals = [" + na + "]\ntriangles = [[0, 1, 2]]\n";
    std::string both = head + "vertices = [" + a + ", " + b + "]\nnormals = [" + na + ", " + nb +
                       "]\ntriangles = [[0, 1, 2], [3, 4, 5]]\n";
    const int w = 52, h = 20;
    for (unsigned flags : {0u, unsigned(SB_SOFT_SKIP)}) {
        sb::Image ia = sbt::render(sbt::scene_from_text(only_a, w, h), SB_INTERP_EA, w, h, flags);
        sb::Image ib = sbt::render(sbt::scene_from_text(both, w, h), SB_INTERP_EA, w, h, flags);
        int general = 0, checked = 0;
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < w; ++i) {
                size_t p = size_t(j) * w + i;
                if (!ia.covered[p]) continue;
                ++checked;
                general += (j == 11 || j == 12) && ia.shade[p] != ia.shade[size_t(j) * w + 5];
                EXPECT_EQ(ib.shade[p], ia.shade[p]) << "flags " << flags << ", pixel " << i << "," << j;
            }
        EXPECT_GT(checked, 60);
        EXPECT_GT(general, 10) << "the right half of rows 11 and 12 takes n2 (the general path)";
    }
}

} // namespace
