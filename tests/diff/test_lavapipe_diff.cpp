// Differential test of the lavapipe backend against the float64 model (issues 16, 17),
// at the cross-backend tolerance of SPEC §3: |shade - model| <= 2e-3 on pixels covered
// by both and not skipped, coverage mismatch <= max(4 px, 0.1 %) of the pixels either
// covers.
// - Scenes: gen.hpp's scene_case (far offsets, slivers, spreads to 179.85 degrees, border
//   crossings, meshes of 10-200 triangles, model scales 1e-30 to 1e30, near-180-degree edges
//   across each border), SB_DIFF_SCENES of them (default 300, as in CI; the benchmark log in
//   pipelines/vulkan/README.md uses 3000).
// - Triangles: the soft test's triangle_case generator, SB_DIFF_VK_TRIANGLES of them
//   (default 300).
// - Interpolants: gouraud, phong, ea, and taylor and quadratic (issue 13), all at the same
//   2e-3 (the soft path's own test allows taylor and quadratic 16 float32 roundings of the
//   polynomial's terms beyond 1e-4; here none is needed: triangle 38, a 1824-px 179.9-degree
//   sliver whose centroid lies 600 px off its 37x7 image, was 0.0133 off the model before
//   spirv/poly.glsl held the expansion point to the image, 1.75e-4 after).
// SB_DIFF_ONLY=scene:INDEX or triangle:INDEX runs one case and prints it as a scene file.
// SB_DIFF_INTERPS=taylor,... checks only those interpolants (a re-run of a long log after a
// change to one pipeline; the other interpolants' rows then read 0).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include "gen.hpp"
#include "model.hpp"
#include "vk_backend.hpp"

namespace {

constexpr uint64_t kSeed = 20261215;
constexpr double kTol = 2e-3;

sb::vk::Context &context() {
    static std::unique_ptr<sb::vk::Context> ctx = sb::vk::create_context({});
    return *ctx;
}

uint64_t env_count(const char *name, uint64_t fallback) {
    const char *v = std::getenv(name);
    return v && *v ? std::strtoull(v, nullptr, 10) : fallback;
}

struct Result {
    size_t union_px = 0, mismatch = 0, compared = 0, over = 0;
    double worst = 0;
    int worst_p = -1;
    size_t budget() const { return std::max<size_t>(4, union_px / 1000); }
    bool ok() const { return mismatch <= budget() && over == 0; }
};

Result compare(const sb::vk::Readback &rb, const model::Image &e) {
    Result r;
    for (size_t p = 0; p < e.covered.size(); ++p) {
        bool a = rb.covered[p] != 0, b = e.covered[p] != 0;
        if (!a && !b) continue;
        ++r.union_px;
        if (a != b) {
            ++r.mismatch;
            continue;
        }
        if (e.skip[p]) continue;
        ++r.compared;
        double d = std::fabs(double(rb.shade[p]) - e.shade[p]);
        if (!(d <= kTol)) ++r.over;
        if (!(d <= r.worst)) r.worst = std::isfinite(d) ? d : INFINITY, r.worst_p = int(p);
    }
    return r;
}

struct Tally {
    size_t cases = 0, failed = 0, compared = 0;
    double worst = 0;
    uint64_t worst_case = 0;
    double worst_k[5] = {}; // per interpolant, in check()'s order
    uint64_t worst_k_case[5] = {};
    std::vector<std::string> first;
};

// Renders one case on lavapipe for every interpolant and compares; "" or the fault.
std::string check(const diffgen::Case &c, Tally &t) {
    const char *names[5] = {"gouraud", "phong", "ea", "taylor", "quadratic"};
    sb_interp interps[5] = {SB_INTERP_GOURAUD, SB_INTERP_PHONG, SB_INTERP_EA, SB_INTERP_TAYLOR, SB_INTERP_QUADRATIC};
    std::string fault;
    const char *only_interps = std::getenv("SB_DIFF_INTERPS");
    for (int k = 0; k < 5; ++k) {
        if (only_interps && *only_interps &&
            ("," + std::string(only_interps) + ",").find("," + std::string(names[k]) + ",") == std::string::npos)
            continue;
        model::Image e = model::render(c.scene.desc, names[k], c.width, c.height);
        if (e.clipped_triangles) return "the generator made a clipped triangle";
        sb::vk::Renderer r(context(), c.scene.desc, interps[k], c.width, c.height, false);
        r.draw();
        sb::vk::Readback rb;
        r.read(rb);
        Result res = compare(rb, e);
        if (std::getenv("SB_DIFF_ONLY") && res.worst_p >= 0) {
            size_t p = size_t(res.worst_p);
            std::printf("  %s: worst at (%zu, %zu): lavapipe %.7g, model %.7g, largest slerp angle %.6f rad\n",
                        names[k], p % size_t(c.width), p / size_t(c.width), double(rb.shade[p]), e.shade[p],
                        e.theta[p]);
        }
        t.compared += res.compared;
        if (res.worst > t.worst) t.worst = res.worst, t.worst_case = c.index;
        if (res.worst > t.worst_k[k]) t.worst_k[k] = res.worst, t.worst_k_case[k] = c.index;
        if (!res.ok() && fault.empty()) {
            char b[300];
            int W = c.width;
            std::snprintf(b, sizeof b,
                          "%s: coverage mismatch %zu (budget %zu), %zu px beyond %g (worst %.3g at (%d, %d))", names[k],
                          res.mismatch, res.budget(), res.over, kTol, res.worst, res.worst_p < 0 ? -1 : res.worst_p % W,
                          res.worst_p < 0 ? -1 : res.worst_p / W);
            fault = b;
        }
    }
    return fault;
}

void run(const char *what, diffgen::Case (*make)(uint64_t, uint64_t), uint64_t n, const char *key) {
    uint64_t first = 0, last = n;
    const char *only = std::getenv("SB_DIFF_ONLY");
    std::string prefix = std::string(key) + ":";
    if (only && *only) {
        if (std::string(only).rfind(prefix, 0) != 0) GTEST_SKIP() << "SB_DIFF_ONLY names another generator";
        first = std::strtoull(only + prefix.size(), nullptr, 10);
        last = first + 1;
        std::printf("%s\n", make(kSeed, first).toml().c_str());
    }
    // SB_DIFF_CATEGORY=NAME keeps the cases of one category (e.g. edge180).
    const char *only_cat = std::getenv("SB_DIFF_CATEGORY");
    std::map<std::string, Tally> by;
    auto t0 = std::chrono::steady_clock::now();
    for (uint64_t i = first; i < last; ++i) {
        diffgen::Case c = make(kSeed, i);
        if (only_cat && *only_cat && c.shape != only_cat) continue;
        Tally &t = by[c.shape];
        ++t.cases;
        std::string fault = check(c, t);
        if (fault.empty()) continue;
        ++t.failed;
        if (t.first.size() < 3) t.first.push_back(c.describe() + ": " + fault);
    }
    double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    size_t failed = 0, cases = 0;
    std::string report;
    std::printf("lavapipe diff (%s): %llu cases in %.1f s\n", what, (unsigned long long)(last - first), secs);
    for (auto &[name, t] : by) {
        std::printf("  %-16s %5zu cases, %4zu failed, %10zu px compared, worst %.3g (case %llu)\n", name.c_str(),
                    t.cases, t.failed, t.compared, t.worst, (unsigned long long)t.worst_case);
        std::printf("  %-16s worst per interpolant: gouraud %.3g, phong %.3g, ea %.3g, taylor %.3g (case %llu), "
                    "quadratic %.3g (case %llu)\n",
                    "", t.worst_k[0], t.worst_k[1], t.worst_k[2], t.worst_k[3], (unsigned long long)t.worst_k_case[3],
                    t.worst_k[4], (unsigned long long)t.worst_k_case[4]);
        failed += t.failed;
        cases += t.cases;
        for (const std::string &f : t.first) report += "  " + f + "\n";
    }
    if (!(only_cat && *only_cat)) {
        EXPECT_EQ(cases, last - first);
    }
    EXPECT_EQ(sb::vk::validation_messages(context()), 0) << "validation errors or warnings (see stderr)";
    EXPECT_EQ(failed, 0u) << "first failures per category (rerun one with SB_DIFF_ONLY=" << key << ":INDEX):\n"
                          << report;
}

TEST(LavapipeDiff, ScenesMatchTheFloat64Model) {
    run("scenes", diffgen::scene_case, env_count("SB_DIFF_SCENES", 300), "scene");
}

TEST(LavapipeDiff, TrianglesMatchTheFloat64Model) {
    run("triangles", diffgen::triangle_case, env_count("SB_DIFF_VK_TRIANGLES", 300), "triangle");
}

} // namespace
