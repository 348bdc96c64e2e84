// Coverage: fans and grids draw every covered pixel exactly once; pixel centres on
// edges follow the top-left rule. An independent half-space check (exact integers on
// the 1/256-snapped vertices) is the reference, not the rasterizer's own code.
#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "stages.h"
#include "test_support.hpp"

namespace {

struct P {
    double x, y;
};

// The half-space test with the top-left rule in y-down window coordinates.
bool covers(P a, P b, P c, int i, int j) {
    int64_t X[3] = {int64_t(sb_snap256(a.x)), int64_t(sb_snap256(b.x)), int64_t(sb_snap256(c.x))};
    int64_t Y[3] = {int64_t(sb_snap256(a.y)), int64_t(sb_snap256(b.y)), int64_t(sb_snap256(c.y))};
    int64_t area = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
    if (area == 0) return false;
    if (area > 0) {
        std::swap(X[1], X[2]);
        std::swap(Y[1], Y[2]);
    } // make it counter-clockwise on screen
    int64_t px = 256 * int64_t(i) + 128, py = 256 * int64_t(j) + 128;
    for (int e = 0; e < 3; ++e) {
        int64_t x0 = X[e], y0 = Y[e], x1 = X[(e + 1) % 3], y1 = Y[(e + 1) % 3];
        // Counter-clockwise on screen (y down): the interior is where this is negative.
        int64_t f = (x1 - x0) * (py - y0) - (y1 - y0) * (px - x0);
        if (f > 0) return false;
        if (f == 0) {
            bool top = y0 == y1 && x1 < x0; // horizontal, interior below
            bool left = y1 > y0;            // going down the screen: interior to its right
            if (!top && !left) return false;
        }
    }
    return true;
}

std::string screen_scene(const std::vector<std::array<P, 3>> &tris) {
    std::ostringstream s;
    s.precision(17);
    s << "cull = \"none\"\n[camera]\nkind = \"screen\"\n[light]\ndirection = [0, 0, 1]\n";
    for (auto &t : tris) {
        s << "[[mesh]]\nvertices = [";
        for (int k = 0; k < 3; ++k) s << (k ? ", " : "") << "[" << t[k].x << ", " << t[k].y << ", 0.5]";
        s << "]\nnormals = [[0,0,1],[0,0,1],[0,0,1]]\ntriangles = [[0, 1, 2]]\n";
    }
    return s.str();
}

// Renders each triangle alone and all together; checks each against the independent
// test, and that the union is drawn once per pixel.
void check_tiling(const std::vector<std::array<P, 3>> &tris, int w, int h, size_t expect_union) {
    std::vector<int> hits(size_t(w) * h, 0);
    for (auto &t : tris) {
        sb::Scene one = sbt::scene_from_text(screen_scene({t}), w, h);
        sb::Image img = sbt::render(one, SB_INTERP_GOURAUD, w, h);
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < w; ++i) {
                bool want = covers(t[0], t[1], t[2], i, j);
                ASSERT_EQ(bool(img.covered[j * w + i]), want) << "pixel " << i << "," << j;
                hits[j * w + i] += want;
            }
    }
    sb::Scene all = sbt::scene_from_text(screen_scene(tris), w, h);
    sb::Image img = sbt::render(all, SB_INTERP_GOURAUD, w, h);
    size_t uni = 0;
    for (size_t p = 0; p < hits.size(); ++p) {
        EXPECT_LE(hits[p], 1) << "double hit at " << p % w << "," << p / w;
        EXPECT_EQ(bool(img.covered[p]), hits[p] > 0);
        uni += hits[p] > 0;
    }
    EXPECT_EQ(uni, expect_union);
}

} // namespace

TEST(Coverage, FanAroundAPixelCentreHasNoGapsAndNoDoubleHits) {
    // Twelve triangles around the pixel centre (20.5, 20.5), rim at irregular radii.
    P c{20.5, 20.5};
    std::vector<std::array<P, 3>> tris;
    std::vector<P> rim;
    for (int k = 0; k < 12; ++k) {
        double a = 2 * M_PI * k / 12, r = 9.0 + 3.0 * ((k * 7) % 5) / 5.0;
        rim.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
    }
    for (int k = 0; k < 12; ++k) tris.push_back({c, rim[k], rim[(k + 1) % 12]});
    // The union is the rim polygon; count its pixels with the same independent test.
    size_t expect = 0;
    for (int j = 0; j < 41; ++j)
        for (int i = 0; i < 41; ++i) {
            bool in = false;
            for (auto &t : tris) in = in || covers(t[0], t[1], t[2], i, j);
            expect += in;
        }
    EXPECT_GT(expect, 250u);
    check_tiling(tris, 41, 41, expect);
}

TEST(Coverage, GridOfTrianglesTilesItsRectangleExactly) {
    // A 5x4 grid of quads split along alternating diagonals, vertices off the pixel grid.
    double x0 = 3.3, y0 = 2.7, dx = 6.15, dy = 5.4;
    std::vector<std::array<P, 3>> tris;
    for (int r = 0; r < 4; ++r)
        for (int q = 0; q < 5; ++q) {
            P a{x0 + q * dx, y0 + r * dy}, b{x0 + (q + 1) * dx, y0 + r * dy};
            P c{x0 + (q + 1) * dx, y0 + (r + 1) * dy}, d{x0 + q * dx, y0 + (r + 1) * dy};
            if ((q + r) % 2) {
                tris.push_back({a, b, c});
                tris.push_back({a, c, d});
            } else {
                tris.push_back({a, b, d});
                tris.push_back({b, c, d});
            }
        }
    // Pixels whose centre lies in [x0, x0 + 5dx) x [y0, y0 + 4dy) (top-left rule on the
    // rectangle): columns 3..33 and rows 2..23 (centres 3.5..33.5 and 2.5..23.5).
    size_t cols = 0, rows = 0;
    for (int i = 0; i < 40; ++i) cols += (i + 0.5 >= x0 && i + 0.5 < x0 + 5 * dx);
    for (int j = 0; j < 30; ++j) rows += (j + 0.5 >= y0 && j + 0.5 < y0 + 4 * dy);
    check_tiling(tris, 40, 30, cols * rows);
}

TEST(Coverage, PixelCentresOnEdgesFollowTheTopLeftRule) {
    // A square with its corners on pixel centres: the top and left edges are in, the
    // bottom and right edges out, the shared diagonal drawn once.
    P a{2.5, 2.5}, b{6.5, 2.5}, c{6.5, 6.5}, d{2.5, 6.5};
    std::vector<std::array<P, 3>> tris = {{a, b, c}, {a, c, d}};
    check_tiling(tris, 10, 10, 16);
    sb::Scene s = sbt::scene_from_text(screen_scene(tris), 10, 10);
    sb::Image img = sbt::render(s, SB_INTERP_GOURAUD, 10, 10);
    for (int j = 0; j < 10; ++j)
        for (int i = 0; i < 10; ++i)
            EXPECT_EQ(bool(img.covered[j * 10 + i]), i >= 2 && i <= 5 && j >= 2 && j <= 5) << i << "," << j;
}

TEST(Coverage, BackFacesAreCulledAndMirroringFlipsTheWinding) {
    // Counter-clockwise in the upright image is front (SPEC §1).
    std::string ccw = "[camera]\nkind = \"screen\"\n[light]\ndirection = [0, 0, 1]\n[[mesh]]\n"
                      "vertices = [[2, 2, 0.5], [2, 12, 0.5], [12, 2, 0.5]]\n"
                      "normals = [[0,0,1],[0,0,1],[0,0,1]]\ntriangles = [[0, 1, 2]]\n";
    std::string cw = ccw;
    cw.replace(cw.find("[[0, 1, 2]]"), 11, "[[0, 2, 1]]");
    auto count = [](const sb::Image &img) {
        size_t n = 0;
        for (auto c : img.covered) n += c;
        return n;
    };
    EXPECT_GT(count(sbt::render(sbt::scene_from_text(ccw, 16, 16), SB_INTERP_PHONG, 16, 16)), 0u);
    EXPECT_EQ(count(sbt::render(sbt::scene_from_text(cw, 16, 16), SB_INTERP_PHONG, 16, 16)), 0u);
    std::string mirrored = cw + "transform = { scale = [-1, 1, 1], translate = [14, 0, 0] }\n";
    EXPECT_GT(count(sbt::render(sbt::scene_from_text(mirrored, 16, 16), SB_INTERP_PHONG, 16, 16)), 0u);
}

TEST(Coverage, SmallTrianglesAndSliversCoverExactlyTheirPixelCentres) {
    // Random triangles of 0.1-4 px, each in its own 5x5-px cell so none overlap, and half of
    // them slivers narrower than a pixel: most cover no pixel centre or one column of them,
    // which the rasterizer sorts out before any setup (raster.c). Each pixel against the
    // independent test of its cell's triangle, for the interpolants whose paths differ
    // (gouraud's, phong's packed and span paths, ea's batches), on image edges too.
    const int cell = 5, n = 14, w = cell * n - 3, h = cell * n - 2; // the last cells cut by the image edge
    std::vector<std::array<P, 3>> tris;
    uint64_t seed = 0x5EEDC0FFEEULL;
    auto rnd = [&seed] {
        seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
        return double(seed >> 11) / double(1ULL << 53);
    };
    for (int cy = 0; cy < n; ++cy)
        for (int cx = 0; cx < n; ++cx) {
            double x0 = cx * cell + 0.5 + 3.0 * rnd(), y0 = cy * cell + 0.5 + 3.0 * rnd();
            double size = 0.1 + 3.9 * rnd() * rnd();
            bool sliver = rnd() < 0.5;
            double wx = sliver ? 0.05 + 0.9 * rnd() : size;
            std::array<P, 3> t = {P{x0, y0}, P{x0 + wx * rnd(), y0 + size}, P{x0 + wx, y0 + size * rnd()}};
            for (auto &p : t) { // inside the cell's 4.5 px
                p.x = std::min(p.x, cx * cell + 4.5);
                p.y = std::min(p.y, cy * cell + 4.5);
            }
            tris.push_back(t);
        }
    int none = 0, one_column = 0;
    for (auto &t : tris) {
        int lo = 1 << 30, hi = -1, any = 0;
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < w; ++i)
                if (covers(t[0], t[1], t[2], i, j)) {
                    lo = std::min(lo, i);
                    hi = std::max(hi, i);
                    any = 1;
                }
        none += !any;
        one_column += any && lo == hi;
    }
    EXPECT_GT(none, 20);
    EXPECT_GT(one_column, 20);
    sb::Scene s = sbt::scene_from_text(screen_scene(tris), w, h);
    for (sb_interp ip : {SB_INTERP_GOURAUD, SB_INTERP_PHONG, SB_INTERP_EA}) {
        sb::Image img = sbt::render(s, ip, w, h);
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < w; ++i) {
                const auto &t = tris[size_t(j / cell) * n + size_t(i / cell)];
                ASSERT_EQ(bool(img.covered[size_t(j) * w + i]), covers(t[0], t[1], t[2], i, j))
                    << "interp " << ip << ", pixel " << i << "," << j;
            }
    }
}

TEST(Coverage, CentresExactlyOnABoundingBoxEdgeAreKept) {
    // The rasterizer's column test and the bucketing's first row both take the first pixel
    // centre at or past a vertex (sb_centre_ceil); a vertex exactly on a centre must count
    // that centre. A 0.4-px sliver whose left edge runs down the centres of column 10 (left
    // edges are in), and a flat-topped triangle whose top edge lies on the centres of row
    // 31, the last row of the first 32-row block (top edges are in): rounded up, the sliver
    // would be dropped whole and row 31 never drawn.
    const int w = 40, h = 40;
    std::array<P, 3> sliver = {P{10.5, 2.0}, P{10.5, 8.0}, P{10.9, 5.0}};
    std::array<P, 3> flat_top = {P{2.0, 31.5}, P{12.0, 31.5}, P{7.0, 36.0}};
    size_t column10 = 0, row31 = 0;
    for (int j = 0; j < h; ++j) {
        column10 += covers(sliver[0], sliver[1], sliver[2], 10, j);
        for (int i = 0; i < w; ++i) row31 += j == 31 && covers(flat_top[0], flat_top[1], flat_top[2], i, j);
    }
    ASSERT_EQ(column10, 6u); // rows 2-7
    ASSERT_EQ(row31, 10u);   // columns 2-11
    for (const auto &t : {sliver, flat_top}) {
        size_t n = 0;
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < w; ++i) n += covers(t[0], t[1], t[2], i, j);
        check_tiling({t}, w, h, n);
    }
}
