// tests/perf/bench_soft.cpp: the benchmark of issue 8 (the fast C software path).
//
// Renders icosphere scenes with the soft path (and with lavapipe, when the Vulkan
// backend is built and --lavapipe is given) and writes one raw row per timed frame
// to --csv, plus a summary (median and min over the frames) on stdout. All ratios in
// PERFORMANCE.md are taken from the summary of one run of this program.
//
//   bench_soft [--frames N] [--warmup N] [--threads N] [--lavapipe] [--csv FILE]
//              [--only fill|ratio|spec|membw|scaling|levels|geo|hash] [--spec]
//              [--size N (ratio, spec, membw)]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "scene.hpp"
#include "soft.h"
#ifdef SB_HAVE_VULKAN
#include "vk_backend.hpp"
#endif

namespace {

struct Options {
    int frames = 30, warmup = 3, threads = 1, level = -1; // --level: only this level in "levels"
    int size = 2048;                                      // --size: the image size of "ratio"
    bool lavapipe = false, spec = false;
    std::string csv, only, interp; // --interp: only this interpolant (for profiling)
};

// A unit icosphere at the origin seen from z = 3 with a vertical field of view that
// leaves a small margin: the sphere fills the image (about 70% of the pixels).
std::string scene_text(int level, bool spec) {
    std::string s = "name = \"bench-sphere\"\n"
                    "[camera]\nkind = \"perspective\"\neye = [0.0, 0.0, 3.0]\ntarget = [0.0, 0.0, 0.0]\n"
                    "fovy_deg = 41.0\nnear = 0.5\nfar = 10.0\n"
                    "[light]\ndirection = [0.3, 0.4, 1.0]\n"
                    "[material]\nkd = 1.0\n";
    if (spec) s += "ks = 0.5\nshininess = 32.0\n";
    s += "[[mesh]]\ngenerator = \"icosphere\"\nlevel = " + std::to_string(level) + "\n";
    return s;
}

sb::Scene make_scene(int level, bool spec, int w, int h) {
    const char *tmp = std::getenv("TMPDIR");
    std::string path =
        std::string(tmp ? tmp : "/tmp") + "/bench_soft_" + std::to_string(getpid()) + (spec ? "_spec" : "") + ".toml";
    std::ofstream(path) << scene_text(level, spec);
    sb::SceneOptions o;
    o.width = w;
    o.height = h;
    o.level = level;
    sb::Scene sc = sb::load_scene(path, o);
    std::remove(path.c_str());
    return sc;
}

struct Cell {
    std::string backend, interp, scene;
    int level, w, h, threads;
    size_t triangles = 0, covered = 0, spans = 0, span_px = 0;
    std::vector<double> ms;
    double median() const {
        std::vector<double> v = ms;
        std::sort(v.begin(), v.end());
        return v.empty() ? 0 : v[v.size() / 2];
    }
    double min() const { return ms.empty() ? 0 : *std::min_element(ms.begin(), ms.end()); }
};

double now_ms() {
    using namespace std::chrono;
    return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

// "bare" is the depth-test-and-write loop with a constant shade (SB_SOFT_BARE).
Cell run_soft(const Options &opt, sb_soft *ctx, const sb::Scene &sc, const std::string &scene_name, int level,
              const std::string &interp, int w, int h, int threads) {
    Cell c{"soft", interp, scene_name, level, w, h, threads, 0, 0, 0, 0, {}};
    if (!opt.interp.empty() && opt.interp != interp) return c;
    bool bare = interp == "bare";
    sb_interp ip = bare ? SB_INTERP_GOURAUD : sb_interp_from_name(interp.c_str());
    unsigned flags = bare ? unsigned(SB_SOFT_BARE) : 0u;
    sb_soft_set_threads(ctx, threads);
    for (int f = 0; f < opt.warmup + opt.frames; ++f) {
        double t0 = now_ms();
        if (sb_soft_render(ctx, &sc.desc, ip, w, h, flags) != SB_OK) {
            std::fprintf(stderr, "soft render failed\n");
            std::exit(1);
        }
        double t1 = now_ms();
        if (f >= opt.warmup) c.ms.push_back(t1 - t0);
    }
    sb_soft_frame fr;
    sb_soft_get_frame(ctx, &fr);
    c.triangles = fr.triangles_in;
    for (size_t i = 0; i < size_t(w) * h; ++i) c.covered += fr.covered[i];
    sb_soft_last_spans(ctx, &c.spans, &c.span_px);
    return c;
}

#ifdef SB_HAVE_VULKAN
Cell run_lavapipe(const Options &opt, sb::vk::Context &vk, const sb::Scene &sc, const std::string &scene_name,
                  int level, const std::string &interp, int w, int h, int threads) {
    Cell c{"lavapipe", interp, scene_name, level, w, h, threads, 0, 0, 0, 0, {}};
    if (!opt.interp.empty() && opt.interp != interp) return c;
    sb::vk::Renderer r(vk, sc.desc, sb_interp_from_name(interp.c_str()), w, h, false);
    for (int f = 0; f < opt.warmup + opt.frames; ++f) {
        sb::vk::FrameTiming t = r.draw();
        if (f >= opt.warmup) c.ms.push_back(t.host_ms);
    }
    sb::vk::Readback rb;
    r.read(rb);
    c.triangles = r.triangles();
    for (uint8_t v : rb.covered) c.covered += v;
    return c;
}
#endif

void print_header() {
    std::printf("%-9s %-9s %-6s %5s %9s %5s %3s %9s %9s %9s %8s %8s %7s\n", "backend", "interp", "scene", "level",
                "tris", "size", "thr", "ms_med", "ms_min", "Mpix/s", "Mtri/s", "covered", "avgspan");
}

void print_cell(const Cell &c) {
    double med = c.median();
    double mpix = c.covered / (med * 1e3), mtri = c.triangles / (med * 1e3);
    double span = c.spans ? double(c.span_px) / c.spans : 0.0;
    std::printf("%-9s %-9s %-6s %5d %9zu %5d %3d %9.3f %9.3f %9.1f %8.2f %8zu %7.1f\n", c.backend.c_str(),
                c.interp.c_str(), c.scene.c_str(), c.level, c.triangles, c.w, c.threads, med, c.min(), mpix, mtri,
                c.covered, span);
    std::fflush(stdout);
}

double median_of(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v[v.size() / 2];
}

// Interleaved rounds on the fill-bound scene: each round renders every interpolant once
// on a 1-thread and a 2-thread context, so that load from other processes on the
// machine falls on all of them alike; the ratios are medians of the per-round ratios.
void run_ratios(const Options &opt, std::vector<Cell> &cells) {
    const int big = opt.size;
    sb::Scene sc = make_scene(3, opt.spec, big, big);
    const char *names[] = {"bare", "gouraud", "phong", "ea", "taylor", "quadratic"};
    constexpr int kN = int(sizeof names / sizeof names[0]);
    sb_soft *ctx[2] = {sb_soft_create(), sb_soft_create()};
    sb_soft_set_threads(ctx[0], 1);
    sb_soft_set_threads(ctx[1], 2);
    std::vector<double> ms[kN][2];
    for (int f = 0; f < opt.warmup + opt.frames; ++f)
        for (int i = 0; i < kN; ++i)
            for (int t = 0; t < 2; ++t) {
                bool bare = i == 0;
                sb_interp ip = bare ? SB_INTERP_GOURAUD : sb_interp_from_name(names[i]);
                double t0 = now_ms();
                sb_soft_render(ctx[t], &sc.desc, ip, big, big, bare ? unsigned(SB_SOFT_BARE) : 0u);
                double t1 = now_ms();
                if (f >= opt.warmup) ms[i][t].push_back(t1 - t0);
            }
    sb_soft_frame fr;
    sb_soft_get_frame(ctx[0], &fr);
    size_t covered = 0;
    for (size_t i = 0; i < size_t(big) * big; ++i) covered += fr.covered[i];
    size_t spans, span_px;
    sb_soft_last_spans(ctx[0], &spans, &span_px);
    for (int i = 0; i < kN; ++i)
        for (int t = 0; t < 2; ++t) {
            Cell c{"soft", names[i], "ratio", 3, big, big, t + 1, fr.triangles_in, covered, spans, span_px, ms[i][t]};
            print_cell(c);
            cells.push_back(c);
        }
    auto ratio = [&](int a, int ta, int b, int tb) {
        std::vector<double> r;
        for (size_t f = 0; f < ms[a][ta].size(); ++f) r.push_back(ms[a][ta][f] / ms[b][tb][f]);
        return median_of(r);
    };
    std::printf("# per-round medians: ea/phong %.3f  ea/gouraud %.3f  phong/gouraud %.3f  gouraud/bare %.3f"
                "  phong/bare %.3f  ea/bare %.3f\n",
                ratio(3, 0, 2, 0), ratio(3, 0, 1, 0), ratio(2, 0, 1, 0), ratio(1, 0, 0, 0), ratio(2, 0, 0, 0),
                ratio(3, 0, 0, 0));
    std::printf("# per-round medians: taylor/gouraud %.3f  taylor/phong %.3f  taylor/bare %.3f  "
                "quadratic/gouraud %.3f  quadratic/phong %.3f  quadratic/bare %.3f\n",
                ratio(4, 0, 1, 0), ratio(4, 0, 2, 0), ratio(4, 0, 0, 0), ratio(5, 0, 1, 0), ratio(5, 0, 2, 0),
                ratio(5, 0, 0, 0));
    std::printf("# 2-thread speed-up (t1/t2): bare %.3f  gouraud %.3f  phong %.3f  ea %.3f  taylor %.3f"
                "  quadratic %.3f\n",
                ratio(0, 0, 0, 1), ratio(1, 0, 1, 1), ratio(2, 0, 2, 1), ratio(3, 0, 3, 1), ratio(4, 0, 4, 1),
                ratio(5, 0, 5, 1));
    sb_soft_destroy(ctx[0]);
    sb_soft_destroy(ctx[1]);
}

// --only spec (issue 15): the specular term's cost. Rounds as in run_ratios over the same
// sphere with ks = 0 and with ks = 0.5, shininess 32 (--spec's material), each of gouraud,
// phong and ea on a 1-thread and a 2-thread context, the two scenes in turn, without first
// in even rounds and with first in odd ones; per interpolant and thread count the median of
// the per-round ratios (with specular) / (without). gouraud is the control: its specular
// term is per vertex, so its ratio shows the bench's own error. (With a fixed order, or an
// untimed frame of the same cell before each timed one, the control read 0.93-0.95 and
// 0.76-0.80: the frame's cost depends on the frame before it.)
void run_spec(const Options &opt) {
    const int big = opt.size;
    sb::Scene sc[2] = {make_scene(3, false, big, big), make_scene(3, true, big, big)};
    const sb_interp ips[3] = {SB_INTERP_GOURAUD, SB_INTERP_PHONG, SB_INTERP_EA};
    sb_soft *ctx[2] = {sb_soft_create(), sb_soft_create()};
    sb_soft_set_threads(ctx[0], 1);
    sb_soft_set_threads(ctx[1], 2);
    std::vector<double> ms[3][2][2]; // [interp][threads][spec]
    for (int f = 0; f < opt.warmup + opt.frames; ++f)
        for (int i = 0; i < 3; ++i)
            for (int t = 0; t < 2; ++t)
                for (int kk = 0; kk < 2; ++kk) {
                    const int k = f % 2 ? 1 - kk : kk;
                    double t0 = now_ms();
                    sb_soft_render(ctx[t], &sc[k].desc, ips[i], big, big, 0u);
                    double t1 = now_ms();
                    if (f >= opt.warmup) ms[i][t][k].push_back(t1 - t0);
                }
    for (int i = 0; i < 3; ++i)
        for (int t = 0; t < 2; ++t) {
            std::vector<double> r;
            for (size_t f = 0; f < ms[i][t][0].size(); ++f) r.push_back(ms[i][t][1][f] / ms[i][t][0][f]);
            std::printf(
                "# spec %-8s %d thr %4d²: ms median without %.3f, with %.3f; per-round median with/without %.3f\n",
                sb_interp_name(ips[i]), t + 1, big, median_of(ms[i][t][0]), median_of(ms[i][t][1]), median_of(r));
        }
    sb_soft_destroy(ctx[0]);
    sb_soft_destroy(ctx[1]);
}

// --only membw (issue 15): the bare frame against the memory-bound limit. Rounds of: one
// bare frame (SB_SOFT_BARE) of the fill-bound sphere, one write of W*H floats (16 MB at
// 2048²) and one write of kDramBytes (256 MB, 8x this machine's 32 MB L3), each by memset
// split over the same number of threads, on 1 and 2 threads. The 16-MB write fits in the
// last-level cache after the first round, so its time is the cache's; the limit is the
// frame's W*H floats at the 256-MB write's bandwidth (memory's). Printed: the medians, both
// bandwidths, and the per-round medians of limit / bare for both (the fraction of the
// memory-bound rate the bare frame reaches, and of the cache-bound one).
constexpr size_t kDramBytes = size_t(256) << 20;

double timed_memset(unsigned char *p, size_t bytes, int threads, int v) {
    double t0 = now_ms();
    if (threads == 1) std::memset(p, v, bytes);
    else {
        std::thread other([&] { std::memset(p + bytes / 2, v, bytes - bytes / 2); });
        std::memset(p, v, bytes / 2);
        other.join();
    }
    return now_ms() - t0;
}

void run_membw(const Options &opt) {
    const int big = opt.size;
    const size_t bytes = size_t(big) * big * sizeof(float);
    sb::Scene sc = make_scene(3, false, big, big);
    std::vector<unsigned char> buf(bytes, 1), dram(kDramBytes, 1);
    sb_soft *ctx[2] = {sb_soft_create(), sb_soft_create()};
    sb_soft_set_threads(ctx[0], 1);
    sb_soft_set_threads(ctx[1], 2);
    std::vector<double> bare[2], write[2], wdram[2];
    for (int f = 0; f < opt.warmup + opt.frames; ++f)
        for (int t = 0; t < 2; ++t) {
            double t0 = now_ms();
            sb_soft_render(ctx[t], &sc.desc, SB_INTERP_GOURAUD, big, big, unsigned(SB_SOFT_BARE));
            double t1 = now_ms();
            int v = f & 1; // a value the compiler cannot drop
            double w = timed_memset(buf.data(), bytes, t + 1, v);
            double wd = timed_memset(dram.data(), kDramBytes, t + 1, v);
            if (f >= opt.warmup) bare[t].push_back(t1 - t0), write[t].push_back(w), wdram[t].push_back(wd);
        }
    for (int t = 0; t < 2; ++t) {
        std::vector<double> r, rc;
        for (size_t f = 0; f < bare[t].size(); ++f) {
            r.push_back(wdram[t][f] * double(bytes) / double(kDramBytes) / bare[t][f]);
            rc.push_back(write[t][f] / bare[t][f]);
        }
        double w = median_of(write[t]), wd = median_of(wdram[t]);
        std::printf("# membw %d thr %4d²: bare ms median %.3f; write of %.0f MB %.3f ms (%.2f GB/s), of %.1f MB "
                    "%.3f ms (%.2f GB/s, cache); per-round median limit/bare %.3f (memory), %.3f (cache)\n",
                    t + 1, big, median_of(bare[t]), kDramBytes / 1e6, wd, kDramBytes / (wd * 1e6), bytes / 1e6, w,
                    bytes / (w * 1e6), median_of(r), median_of(rc));
    }
    volatile unsigned char sink = buf[size_t(opt.frames) % buf.size()] + dram[size_t(opt.frames) % dram.size()];
    (void)sink;
    sb_soft_destroy(ctx[0]);
    sb_soft_destroy(ctx[1]);
}

// --only hash: an FNV-1a hash of every output buffer, per scene, interpolant and thread
// count (to check that a change leaves the image bit-identical, and across threads).
void run_hashes(const Options &opt) {
    const char *names[] = {"bare",   "gouraud",   "phong",      "ea",           "ea-direct",
                           "taylor", "quadratic", "taylor-f64", "quadratic-f64"};
    for (int level : {0, 3, 5})
        for (int size : {333, 1024, 2048})
            for (const char *ip : names)
                for (int threads : {1, 2, 3})
                    for (unsigned extra : {0u, unsigned(SB_SOFT_NORMALS | SB_SOFT_SKIP)}) {
                        if (sb_interp_is_reference(sb_interp_from_name(ip)) && (size > 1024 || level > 3)) continue;
                        sb::Scene sc = make_scene(level, opt.spec, size, size);
                        sb_soft *ctx = sb_soft_create();
                        sb_soft_set_threads(ctx, threads);
                        bool bare = std::strcmp(ip, "bare") == 0;
                        sb_interp in = bare ? SB_INTERP_GOURAUD : sb_interp_from_name(ip);
                        unsigned flags = extra | (bare ? unsigned(SB_SOFT_BARE) : 0u);
                        sb_soft_render(ctx, &sc.desc, in, size, size, flags);
                        sb_soft_frame fr;
                        sb_soft_get_frame(ctx, &fr);
                        uint64_t h = 1469598103934665603ull;
                        auto mix = [&](const void *p, size_t n) {
                            const unsigned char *b = static_cast<const unsigned char *>(p);
                            for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
                        };
                        size_t n = size_t(size) * size;
                        mix(fr.shade, n * 4);
                        mix(fr.depth, n * 4);
                        if (fr.normals) mix(fr.normals, n * 12);
                        if (fr.skip) mix(fr.skip, n);
                        std::printf("hash level %d size %d %-9s threads %d flags %u %016llx\n", level, size, ip,
                                    threads, extra, (unsigned long long)h);
                        sb_soft_destroy(ctx);
                    }
}

} // namespace

int main(int argc, char **argv) {
    Options opt;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto next = [&]() -> std::string {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "bench_soft: %s needs a value\n", a.c_str());
                std::exit(2);
            }
            return argv[++i];
        };
        if (a == "--frames") opt.frames = std::atoi(next().c_str());
        else if (a == "--warmup") opt.warmup = std::atoi(next().c_str());
        else if (a == "--threads") opt.threads = std::atoi(next().c_str());
        else if (a == "--lavapipe") opt.lavapipe = true;
        else if (a == "--spec") opt.spec = true;
        else if (a == "--csv") opt.csv = next();
        else if (a == "--only") opt.only = next();
        else if (a == "--interp") opt.interp = next();
        else if (a == "--level") opt.level = std::atoi(next().c_str());
        else if (a == "--size") opt.size = std::atoi(next().c_str());
        else {
            std::fprintf(
                stderr,
                "usage: bench_soft [--frames N] [--warmup N] [--threads N] [--lavapipe]\n"
                "                  [--spec] [--csv FILE] [--only fill|ratio|spec|membw|scaling|levels|geo|hash]\n");
            return 2;
        }
    }
    if (opt.frames < 1 || opt.threads < 1) {
        std::fprintf(stderr, "bench_soft: --frames and --threads must be >= 1\n");
        return 2;
    }
    std::printf("# soft SIMD level: %s; threads %d; %d frames after %d warm-up\n", sb_soft_simd_level(), opt.threads,
                opt.frames, opt.warmup);
    std::vector<Cell> cells;
    sb_soft *ctx = sb_soft_create();
#ifdef SB_HAVE_VULKAN
    std::unique_ptr<sb::vk::Context> vk;
    if (opt.lavapipe) {
        sb::vk::DeviceOptions dopt;
        dopt.threads = opt.threads;
        vk = sb::vk::create_context(dopt);
        std::printf("# lavapipe: %s, LP_NUM_THREADS=%d\n", sb::vk::device_info(*vk).driver_info.c_str(), opt.threads);
    }
#else
    if (opt.lavapipe) std::printf("# lavapipe: the Vulkan backend is not built\n");
#endif
    print_header();
    auto add = [&](Cell c) {
        if (c.ms.empty()) return;
        print_cell(c);
        cells.push_back(std::move(c));
    };
    auto want = [&](const char *part) { return opt.only.empty() || opt.only == part; };
    const int big = 2048;
    if (want("fill")) {
        sb::Scene sc = make_scene(3, opt.spec, big, big);
        for (const char *ip : {"bare", "gouraud", "phong", "ea", "ea-direct", "taylor", "quadratic"})
            add(run_soft(opt, ctx, sc, "fill", 3, ip, big, big, opt.threads));
#ifdef SB_HAVE_VULKAN
        if (vk)
            for (const char *ip : {"gouraud", "phong", "ea", "taylor", "quadratic"})
                add(run_lavapipe(opt, *vk, sc, "fill", 3, ip, big, big, opt.threads));
#endif
    }
    if (want("ratio")) run_ratios(opt, cells);
    if (opt.only == "spec") run_spec(opt);
    if (opt.only == "membw") run_membw(opt);
    if (opt.only == "hash") run_hashes(opt);
    if (want("scaling")) {
        sb::Scene sc = make_scene(3, opt.spec, big, big);
        for (int t : {1, 2})
            for (const char *ip : {"gouraud", "phong", "ea", "taylor", "quadratic"})
                add(run_soft(opt, ctx, sc, "fill", 3, ip, big, big, t));
    }
    if (want("levels")) {
        for (int level = 3; level <= 7; ++level) {
            if (opt.level >= 0 && level != opt.level) continue;
            sb::Scene sc = make_scene(level, opt.spec, big, big);
            for (const char *ip : {"gouraud", "phong", "ea", "taylor", "quadratic"})
                add(run_soft(opt, ctx, sc, "levels", level, ip, big, big, opt.threads));
        }
    }
    if (want("geo")) {
        sb::Scene sc = make_scene(8, opt.spec, 1024, 1024);
        for (const char *ip : {"bare", "gouraud", "phong", "ea"})
            add(run_soft(opt, ctx, sc, "geo", 8, ip, 1024, 1024, opt.threads));
#ifdef SB_HAVE_VULKAN
        if (vk) add(run_lavapipe(opt, *vk, sc, "geo", 8, "gouraud", 1024, 1024, opt.threads));
#endif
    }
    sb_soft_destroy(ctx);
    if (!opt.csv.empty()) {
        std::ofstream out(opt.csv);
        out << "schema_version,backend,interp,scene,mesh_level,width,height,threads,triangles,covered,"
               "spans,span_px,simd,frame,ms\n";
        for (const Cell &c : cells)
            for (size_t f = 0; f < c.ms.size(); ++f)
                out << 1 << ',' << c.backend << ',' << c.interp << ',' << c.scene << ',' << c.level << ',' << c.w << ','
                    << c.h << ',' << c.threads << ',' << c.triangles << ',' << c.covered << ',' << c.spans << ','
                    << c.span_px << ',' << sb_soft_simd_level() << ',' << f << ',' << c.ms[f] << '\n';
    }
    return 0;
}
