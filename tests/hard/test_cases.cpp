// The hard-case suite (issue 6): every meshes/scenes/hard/*.toml on soft x {gouraud,
// phong, ea, ea-direct, taylor, quadratic and their f64 references} and lavapipe x
// {gouraud, phong, ea, taylor, quadratic}, with the checks its header names (see
// meshes/scenes/hard/README.md).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "hard_support.hpp"
#include "runner.hpp"
#include "shading.h"
#include "../soft/test_support.hpp"

namespace {

const sb_interp kSoftInterps[] = {SB_INTERP_GOURAUD,    SB_INTERP_PHONG,        SB_INTERP_EA,
                                  SB_INTERP_EA_DIRECT,  SB_INTERP_TAYLOR,       SB_INTERP_QUADRATIC,
                                  SB_INTERP_TAYLOR_F64, SB_INTERP_QUADRATIC_F64};
// taylor and quadratic (issue 13) are not bounded by [0, ka + kd + ks]: SPEC §2 clamps each
// term below at 0, and their polynomials overshoot Phong where the normals turn far
// (quadratic's value is its own, unclamped; taylor's N.L is unclamped above). They must
// stay finite, and their SB_SOFT_NORMALS output is gouraud's normalized lerp.
bool bounded(sb_interp in) { return sb_interp_has_normal(in) || in == SB_INTERP_GOURAUD; }
const sb_interp kVkInterps[] = {SB_INTERP_GOURAUD, SB_INTERP_PHONG, SB_INTERP_EA, SB_INTERP_TAYLOR,
                                SB_INTERP_QUADRATIC};

class HardCase : public ::testing::TestWithParam<hard::Case> {
protected:
    void SetUp() override {
        c_ = GetParam();
        scene_ = std::make_unique<sb::Scene>(sbt::load(c_.path, c_.width, c_.height));
    }
    sb::Image soft(sb_interp interp, int threads = 1) const {
        return hard::soft(*scene_, interp, c_.width, c_.height, threads);
    }
    const sb_material &mat() const { return scene_->desc.material; }
    hard::Case c_;
    std::unique_ptr<sb::Scene> scene_;
};

std::string name_of(const ::testing::TestParamInfo<hard::Case> &info) {
    std::string n;
    for (char ch : info.param.name) n += std::isalnum((unsigned char)ch) ? ch : '_';
    return n;
}

// Every soft interpolant: finite, in range (taylor, quadratic: finite), unit normals; the same
// image on 1 and 2 threads.
TEST_P(HardCase, SoftFiniteInRange) {
    for (sb_interp in : kSoftInterps) {
        SCOPED_TRACE(sb_interp_name(in));
        sb::Image img = soft(in);
        EXPECT_EQ(hard::check_image(img, mat(), sb_interp_has_normal(in), bounded(in)), "");
        sb::Image img2 = soft(in, 2);
        EXPECT_EQ(img.shade, img2.shade) << "thread count changes the image";
        EXPECT_EQ(img.covered, img2.covered);
    }
}

// Only the cases whose header defines an ea result (the rest, e.g. a degenerate or
// near-opposite case, have none to compare) are instantiated for this check.
class HardCaseEa : public HardCase {};

std::vector<hard::Case> ea_cases() {
    std::vector<hard::Case> out;
    for (const hard::Case &c : hard::all_cases())
        if (c.has("ea")) out.push_back(c);
    return out;
}

TEST_P(HardCaseEa, EaWithin1e4OfEaDirect) {
    sb::Image a = soft(SB_INTERP_EA), d = soft(SB_INTERP_EA_DIRECT);
    ASSERT_EQ(a.covered, d.covered);
    double worst = 0, worst_n = 0;
    size_t compared = 0, worst_p = 0;
    for (size_t p = 0; p < a.shade.size(); ++p) {
        if (!a.covered[p] || ((a.skip[p] | d.skip[p]) & SB_SKIP_NEAR_OPPOSITE)) continue;
        ++compared;
        double e = std::fabs(double(a.shade[p]) - d.shade[p]), en = 0;
        for (int q = 0; q < 3; ++q) en += std::pow(double(a.normals[3 * p + q]) - d.normals[3 * p + q], 2);
        if (e > worst) worst = e, worst_p = p;
        worst_n = std::max(worst_n, std::sqrt(en));
    }
    EXPECT_LE(worst, 1e-4) << "at pixel (" << worst_p % c_.width << ", " << worst_p / c_.width << ")";
    EXPECT_LE(worst_n, 1e-4) << "normal error";
    RecordProperty("ea_max_err", std::to_string(worst));
    RecordProperty("ea_compared", std::to_string(compared));
}

// taylor and quadratic (issue 13): the float32 kernels within 1e-4 of their float64
// definitions on the hard cases, off the pixels the C path marks.
TEST_P(HardCase, PolyWithin1e4OfTheirF64Definitions) {
    for (auto [k, d] :
         {std::pair{SB_INTERP_TAYLOR, SB_INTERP_TAYLOR_F64}, std::pair{SB_INTERP_QUADRATIC, SB_INTERP_QUADRATIC_F64}}) {
        SCOPED_TRACE(sb_interp_name(k));
        sb::Image a = soft(k), b = soft(d);
        ASSERT_EQ(a.covered, b.covered);
        double worst = 0;
        size_t worst_p = 0;
        for (size_t p = 0; p < a.shade.size(); ++p) {
            if (!a.covered[p] || ((a.skip[p] | b.skip[p]) & SB_SKIP_NEAR_OPPOSITE)) continue;
            double e = std::fabs(double(a.shade[p]) - b.shade[p]);
            if (e > worst) worst = e, worst_p = p;
        }
        EXPECT_LE(worst, 1e-4) << "at pixel (" << worst_p % c_.width << ", " << worst_p / c_.width << ")";
    }
}

TEST_P(HardCase, ExactExpectations) {
    std::string n = c_.value("covered");
    if (!n.empty()) {
        for (sb_interp in : kSoftInterps) {
            sb::Image img = soft(in);
            size_t count = 0;
            for (uint8_t v : img.covered) count += v;
            EXPECT_EQ(count, std::stoul(n)) << sb_interp_name(in);
        }
    }
    if (c_.has("const")) {
        const sb::MeshData &m = scene_->meshes[0];
        double n0[3] = {m.normals[0], m.normals[1], m.normals[2]};
        double want = sb_shade_ref(&scene_->desc, n0);
        for (sb_interp in : kSoftInterps) {
            sb::Image img = soft(in);
            for (size_t p = 0; p < img.shade.size(); ++p) {
                if (img.covered[p]) {
                    ASSERT_NEAR(img.shade[p], want, 1e-6) << sb_interp_name(in) << " pixel " << p;
                }
            }
        }
    }
    if (c_.has("coverage")) {
        std::vector<uint8_t> ref = hard::reference_coverage(*scene_, c_.width, c_.height);
        for (sb_interp in : kSoftInterps) {
            sb::Image img = soft(in);
            size_t diff = 0, first = 0;
            for (size_t p = 0; p < ref.size(); ++p)
                if (ref[p] != img.covered[p] && !diff++) first = p;
            EXPECT_EQ(diff, 0u) << sb_interp_name(in) << ": first at (" << first % c_.width << ", " << first / c_.width
                                << ")";
        }
    }
    std::string same = c_.value("same-as");
    if (!same.empty()) {
        sb::Scene ref = sbt::load(std::string(SB_HARD_DIR) + "/" + same, c_.width, c_.height);
        for (sb_interp in : kSoftInterps) {
            sb::Image a = soft(in), b = hard::soft(ref, in, c_.width, c_.height);
            ASSERT_EQ(a.covered, b.covered);
            for (size_t p = 0; p < a.shade.size(); ++p)
                ASSERT_NEAR(a.shade[p], b.shade[p], 1e-6) << sb_interp_name(in) << " pixel " << p;
        }
    }
    if (c_.has("first-wins")) {
        // Triangle 0 alone and triangle 2 alone: the full image is triangle 2 where it
        // covers (it is closer), else triangle 0 where that covers (first of equal depths).
        auto only = [&](size_t t) {
            sb::Scene s = *scene_;
            std::vector<uint32_t> ix(s.meshes[0].indices.begin() + 3 * t, s.meshes[0].indices.begin() + 3 * t + 3);
            s.meshes[0].indices = ix;
            s.refresh();
            return s;
        };
        sb::Scene s0 = only(0), s2 = only(2);
        for (sb_interp in : kSoftInterps) {
            sb::Image full = soft(in), a = hard::soft(s0, in, c_.width, c_.height),
                      c = hard::soft(s2, in, c_.width, c_.height);
            size_t ties = 0;
            for (size_t p = 0; p < full.shade.size(); ++p) {
                if (c.covered[p]) {
                    ASSERT_EQ(full.shade[p], c.shade[p]) << sb_interp_name(in) << " pixel " << p;
                } else if (a.covered[p]) {
                    ASSERT_EQ(full.shade[p], a.shade[p]) << sb_interp_name(in) << " pixel " << p;
                }
                ties += (full.skip[p] & SB_SKIP_DEPTH_TIE) != 0;
            }
            EXPECT_GT(ties, 0u) << "the overlap is not marked as a depth tie";
        }
    }
    if (c_.has("timed")) {
        auto t0 = std::chrono::steady_clock::now();
        for (sb_interp in : kSoftInterps) (void)soft(in);
        double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        // 8 interpolants x ~16k px x 4 rows, twice (plain and with the masks): linear work
        // is milliseconds; a quadratic span loop would be ~1e9 steps.
        EXPECT_LT(s, 10.0);
        RecordProperty("soft_seconds", std::to_string(s));
    }
}

#ifdef SB_HAVE_VULKAN
sb::Backends &backends() {
    static sb::Backends b;
    return b;
}
#endif

// Soft vs lavapipe (SPEC §3): coverage within max(4 px, 0.1%); shades within 2e-3 off the
// skipped pixels; clipped pixels finite and in range; in the project zone the same rule.
TEST_P(HardCase, SoftVsLavapipe) {
#ifndef SB_HAVE_VULKAN
    GTEST_SKIP() << "built without the Vulkan backend (SB_HAVE_VULKAN undefined)";
#else
    sb::BackendChoice choice;
    choice.backend = "lavapipe";
    for (sb_interp in : kVkInterps) {
        SCOPED_TRACE(sb_interp_name(in));
        sb::Image s = soft(in);
        std::unique_ptr<sb::Runner> r;
        ASSERT_NO_THROW(r = backends().make(choice, *scene_, in, c_.width, c_.height));
        r->frame();
        sb::Image v = r->read(true);
        ASSERT_EQ(v.width, c_.width);
        ASSERT_EQ(v.height, c_.height);
        EXPECT_EQ(hard::check_image(v, mat(), sb_interp_has_normal(in), bounded(in)), "") << "lavapipe";
        hard::Cross x = hard::compare(s, v, mat());
        RecordProperty(std::string("cross_") + sb_interp_name(in), x.summary());
        std::printf("%s %s: %s\n", c_.name.c_str(), sb_interp_name(in), x.summary().c_str());
        EXPECT_TRUE(x.coverage_ok()) << x.summary();
        if (c_.has("cross")) {
            EXPECT_EQ(x.over, 0u) << x.summary();
        }
        EXPECT_EQ(x.clipped_bad, 0u) << x.summary();
        std::string n = c_.value("covered");
        if (!n.empty()) {
            size_t count = 0;
            for (uint8_t c : v.covered) count += c;
            EXPECT_EQ(count, std::stoul(n)) << "lavapipe";
        }
        // The project zone: the same nearest-endpoint rule, so the shades agree except on
        // the few pixels next to the switch at t = 1/2 (one per row per switching slerp).
        if (c_.has("rule")) {
            if (in == SB_INTERP_EA) {
                EXPECT_GT(x.skipped_opposite, 0u) << "no pixel in the project zone";
            }
            EXPECT_LE(double(x.opposite_over), std::max(8.0, 0.05 * x.skipped_opposite)) << x.summary();
        }
    }
#endif
}

INSTANTIATE_TEST_SUITE_P(Scenes, HardCase, ::testing::ValuesIn(hard::all_cases()), name_of);
INSTANTIATE_TEST_SUITE_P(Scenes, HardCaseEa, ::testing::ValuesIn(ea_cases()), name_of);

} // namespace
