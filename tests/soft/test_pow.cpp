// The span kernels' specular power (span_math.h: vpow01, issue 15) against libm's powf,
// on both kernel builds: 2^21 points with x over [0, 1] (0 and 1 themselves, denormals,
// values just below 1 where the highlight is, and uniform and log-uniform samples) and
// shininess s from 1 to 1000 (both ends exactly, and log-uniform between).
//
// The bound: |vpow01(x, s) - powf(x, s)| <= 2.5e-7, so a specular term ks x^s moves by at
// most 2.5e-7 ks (1e-6 absolute for ks <= 4). In ulps it is a few where the power is near 1
// (<= 2 ulp where x^s >= 1/2), and grows as the power falls (y = s log2 x carries an error of
// about |y| 2^-23, a relative error of the power of |y| ln2 2^-23: 19 ulp at x^s = 1e-3):
// the absolute bound is the one that holds, and the one the shade needs.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "kernel_support.hpp"

namespace {

struct Domain {
    std::vector<float> x;
    std::vector<float> s;
};

Domain domain() {
    Domain d;
    std::mt19937_64 g(15);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    // x: the edges, denormals, the top of the range, uniform and log-uniform.
    d.x = {0.0f,
           1.0f,
           FLT_MIN,
           std::nextafter(FLT_MIN, 0.0f),
           1e-45f,
           1e-40f,
           0.5f,
           std::nextafter(1.0f, 0.0f),
           std::nextafter(1.0f, 2.0f)};
    for (int i = 0; i < 4096; ++i) d.x.push_back(std::nextafter(1.0f, 0.0f) - float(i) * 0x1p-24f);
    for (int i = 0; i < 2048; ++i) {
        uint32_t bits = uint32_t(g() % 0x00800000u); // a denormal
        float f;
        std::memcpy(&f, &bits, sizeof f);
        d.x.push_back(f);
    }
    while (d.x.size() < 8192 + 4096) d.x.push_back(float(u(g)));
    while (d.x.size() < 16384) d.x.push_back(float(std::exp2(-150.0 * u(g))));
    // s: both ends, integers, log-uniform.
    d.s = {1.0f, 1000.0f, 2.0f, 32.0f, 100.0f, 500.0f};
    while (d.s.size() < 128) d.s.push_back(float(std::exp(u(g) * std::log(1000.0))));
    return d;
}

class SpecularPow : public ::testing::TestWithParam<int> {}; // SB_POW_FUSED, _ROUNDED, _SHADE

TEST_P(SpecularPow, WithinItsBoundOfLibmOnBothBuilds) {
    const int rounded = GetParam();
    Domain d = domain();
    ASSERT_GE(d.x.size() * d.s.size(), size_t(1) << 21);
    int builds = 0;
    for (const sb_span_kernels *k : sbt::kKernels) {
        if (!sbt::runnable(k)) continue;
        ++builds;
        double worst = 0, worst_x = 0, worst_s = 0, worst_ulp_half = 0, worst_ulp_milli = 0;
        size_t points = 0;
        std::vector<float> out(d.x.size());
        for (float s : d.s) {
            k->pow(d.x.data(), s, out.data(), int(d.x.size()), rounded);
            for (size_t i = 0; i < d.x.size(); ++i, ++points) {
                float ref = std::pow(d.x[i], s); // libm powf
                ASSERT_TRUE(std::isfinite(out[i])) << k->name << " x=" << d.x[i] << " s=" << s;
                double err = std::fabs(double(out[i]) - double(ref));
                if (err > worst) worst = err, worst_x = d.x[i], worst_s = s;
                double ulp = std::nextafter(ref, 2.0f) - ref;
                if (ref >= 0.5f) worst_ulp_half = std::fmax(worst_ulp_half, err / ulp);
                if (ref >= 1e-3f) worst_ulp_milli = std::fmax(worst_ulp_milli, err / ulp);
            }
            // The edges exactly: 0 and 1 are fixed points, the denormals give the powf value to the bound.
            EXPECT_EQ(out[0], 0.0f) << k->name;
            EXPECT_EQ(out[1], 1.0f) << k->name;
        }
        std::printf("  %s %s: %zu points, max |pow - powf| = %.3g (x = %.9g, s = %.6g); max ulp "
                    "where x^s >= 1/2: %.1f, where x^s >= 1e-3: %.1f\n",
                    k->name,
                    rounded == SB_POW_SHADE ? "shade"
                    : rounded               ? "vpow01r"
                                            : "vpow01",
                    points, worst, worst_x, worst_s, worst_ulp_half, worst_ulp_milli);
        EXPECT_LE(worst, 2.5e-7) << k->name;
        EXPECT_LE(worst_ulp_half, 2.0) << k->name;
    }
    EXPECT_GE(builds, 1);
}

// taylor's power (vpow01r, rounded products) gives the same bits in both kernel builds, on
// the whole domain; that is what keeps taylor's images bit-identical across them.
TEST(SpecularPowRounded, SameBitsInBothBuilds) {
    const sb_span_kernels *a = &sb_span_kernels_avx2, *b = &sb_span_kernels_scalar;
    if (!sbt::runnable(a)) GTEST_SKIP() << "this CPU cannot run the AVX2 build";
    Domain d = domain();
    std::vector<float> oa(d.x.size()), ob(d.x.size());
    size_t differ = 0, fused_differ = 0;
    for (float s : d.s) {
        a->pow(d.x.data(), s, oa.data(), int(d.x.size()), 1);
        b->pow(d.x.data(), s, ob.data(), int(d.x.size()), 1);
        differ += std::memcmp(oa.data(), ob.data(), oa.size() * sizeof(float)) != 0;
        a->pow(d.x.data(), s, oa.data(), int(d.x.size()), 0);
        b->pow(d.x.data(), s, ob.data(), int(d.x.size()), 0);
        fused_differ += std::memcmp(oa.data(), ob.data(), oa.size() * sizeof(float)) != 0;
    }
    EXPECT_EQ(differ, 0u) << "vpow01r differs between the builds for " << differ << " of " << d.s.size()
                          << " shininesses";
    // The fused vpow01 does differ (FMA against separate roundings): so the comparison sees bits.
    EXPECT_GT(fused_differ, 0u);
}

INSTANTIATE_TEST_SUITE_P(
    Forms, SpecularPow, ::testing::Values(int(SB_POW_FUSED), int(SB_POW_ROUNDED), int(SB_POW_SHADE)),
    [](const ::testing::TestParamInfo<int> &i) {
        return std::string(i.param == SB_POW_SHADE ? "Shade" : i.param == SB_POW_ROUNDED ? "Rounded" : "Fused");
    });

// The power the shading uses for an integer shininess (vpowi: binary powering in double,
// one rounding to float), for every n in [1, SB_POW_INT_MAX]: within 1 ulp of libm's powf
// at every x of the domain (denormal results included, their ulp being 2^-149), 0 exactly
// where powf gives 0, and the same bits in both kernel builds: the 16,384 points of the
// domain per n and build (2^25 in all with both builds), and the zero threshold x0 itself
// with the floats next to it.
TEST(SpecularPowInteger, OneUlpOfLibmAndSameBitsInBothBuilds) {
    Domain d = domain();
    const size_t base = d.x.size();
    d.x.resize(base + 8);
    std::vector<float> oa(d.x.size()), ob(d.x.size());
    size_t points = 0, differ = 0, zero_mismatch = 0;
    double worst_ulp = 0;
    unsigned worst_n = 0;
    float worst_x = 0;
    for (unsigned n = 1; n <= SB_POW_INT_MAX; ++n) {
        unsigned pn;
        float x0;
        sb_pow_plan(float(n), &pn, &x0);
        ASSERT_EQ(pn, n);
        ASSERT_LE(std::pow(double(x0), double(n)), 0x1p-150 * (1 + 1e-12)) << n; // below x0 it rounds to 0
        // x0, the two floats below it and the five above it.
        d.x[base] = x0;
        d.x[base + 1] = std::nextafter(x0, 0.0f);
        d.x[base + 2] = std::nextafter(d.x[base + 1], 0.0f);
        for (size_t j = 3; j < 8; ++j) d.x[base + j] = std::nextafter(j == 3 ? x0 : d.x[base + j - 1], 1.0f);
        bool first = true;
        for (const sb_span_kernels *k : sbt::kKernels) {
            if (!sbt::runnable(k)) continue;
            std::vector<float> &out = first ? oa : ob;
            k->pow(d.x.data(), float(n), out.data(), int(d.x.size()), SB_POW_SHADE);
            for (size_t i = 0; i < d.x.size(); ++i, ++points) {
                float ref = std::pow(d.x[i], float(n));
                ASSERT_TRUE(std::isfinite(out[i])) << k->name << " x=" << d.x[i] << " n=" << n;
                if ((ref == 0.0f) != (out[i] == 0.0f)) ++zero_mismatch;
                double ulp = double(std::nextafter(ref, 2.0f)) - double(ref);
                double e = std::fabs(double(out[i]) - double(ref)) / ulp;
                if (e > worst_ulp) worst_ulp = e, worst_n = n, worst_x = d.x[i];
            }
            EXPECT_EQ(out[0], 0.0f);
            EXPECT_EQ(out[1], 1.0f);
            if (!first) differ += std::memcmp(oa.data(), ob.data(), oa.size() * sizeof(float)) != 0;
            first = false;
        }
    }
    std::printf("  vpowi: %zu points, n = 1..%u: max %.2f ulp from powf (n = %u, x = %.9g); %zu zero mismatches\n",
                points, SB_POW_INT_MAX, worst_ulp, worst_n, double(worst_x), zero_mismatch);
    EXPECT_GE(points, size_t(1) << 24);
    EXPECT_LE(worst_ulp, 1.0);
    EXPECT_EQ(zero_mismatch, 0u);
    EXPECT_EQ(differ, 0u) << "vpowi differs between the builds for " << differ << " shininesses";
}

// Where the plan takes vpowi and where it does not: integers in [1, SB_POW_INT_MAX] only.
TEST(SpecularPowInteger, PlanTakesOnlyIntegersInRange) {
    unsigned n;
    float x0;
    for (float s : {0.5f, 1.5f, 31.999998f, 32.000004f, 1025.0f, 2048.0f, 1e6f, 0.0f}) {
        sb_pow_plan(s, &n, &x0);
        EXPECT_EQ(n, 0u) << s;
    }
    for (float s : {1.0f, 2.0f, 32.0f, 100.0f, 1000.0f, 1024.0f}) {
        sb_pow_plan(s, &n, &x0);
        EXPECT_EQ(n, unsigned(s)) << s;
        EXPECT_GE(x0, 0.0f); // 0 for n = 1: 2^-150 itself rounds to 0
        // x0 is the largest such float: the next one's power is above 2^-150.
        EXPECT_GT(std::pow(double(std::nextafter(x0, 1.0f)), double(n)), 0x1p-150 * (1 - 1e-12)) << s;
    }
}

// Below shininess 1 (SPEC §2 allows any s > 0) the denormals matter: x^s is not tiny.
TEST(SpecularPowEdges, DenormalsAreNotFlushedBelowShininessOne) {
    const float x[8] = {1e-40f, 1e-45f, FLT_MIN, 1e-30f, 0.25f, 0.0f, 1.0f, 0.9f};
    for (const sb_span_kernels *k : sbt::kKernels) {
        if (!sbt::runnable(k)) continue;
        float out[8];
        for (int rounded : {int(SB_POW_FUSED), int(SB_POW_ROUNDED), int(SB_POW_SHADE)})
            for (float s : {0.05f, 0.5f}) {
                k->pow(x, s, out, 8, rounded);
                for (int i = 0; i < 8; ++i)
                    EXPECT_NEAR(out[i], std::pow(x[i], s), 2.5e-7 + 1e-6 * std::pow(x[i], s))
                        << k->name << " x=" << x[i] << " s=" << s << " rounded=" << rounded;
            }
    }
}

} // namespace
