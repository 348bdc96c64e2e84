// tests/vulkan/vk_variants.cpp: each of the backend's own choices measured on its own
// (issues 15 and 17; the tables in pipelines/vulkan/README.md).
//
// One scene, for every size and pipeline: one Renderer per variant (sb::vk::Variant, and
// lavapipe contexts with other LP_NUM_THREADS), all made up front, then rounds in which
// every variant draws one frame, in a rotating order, so that load from other processes
// falls on all alike. Writes one raw row per timed frame (CSV) and prints, per cell, the
// median host time (which includes the host transform) and GPU time of each variant and
// the median over rounds of its time ratio to the first variant (the default, unless
// --variants names others first).
//
// usage: vk_variants --scene FILE [--sizes 256,1024,2048] [--pipelines gouraud,phong]
//                    [--variants default,gpu-transform,...] [--frames N] [--warmup N]
//                    [--csv FILE]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "scene.hpp"
#include "vk_backend.hpp"

namespace {

struct Named {
    std::string name;
    sb::vk::Variant v;
    int threads = 0; // > 0: its own context with LP_NUM_THREADS
};

std::vector<Named> all_variants() {
    using V = sb::vk::Variant;
    std::vector<Named> out;
    auto add = [&](const char *name, auto edit, int threads = 0) {
        Named n{name, V(), threads};
        edit(n.v);
        out.push_back(n);
    };
    add("default", [](V &) {});
    add("gpu-transform", [](V &v) { v.host_transform = false; });
    add("rg32f", [](V &v) { v.target = V::Target::rg32f; });
    add("rgba32f", [](V &v) { v.target = V::Target::rgba32f; });
    add("clear-colour", [](V &v) { v.clear_colour = true; });
    add("no-guard-band", [](V &v) { v.guard_band = false; });
    add("heap-trim", [](V &v) { v.heap_trim = true; });
    add("fb-margin", [](V &v) { v.fb_margin = V::FbMargin::always; });
    add("no-fb-margin", [](V &v) { v.fb_margin = V::FbMargin::never; });
    add("interleaved", [](V &v) { v.interleaved = true; });
    add("u16", [](V &v) { v.indices = V::Indices::u16; });
    add("soup", [](V &v) { v.indices = V::Indices::none; });
    add("exact-fallback", [](V &v) { v.force_exact_fallback = true; });
    add("no-timestamps", [](V &v) { v.timestamps = false; });
    add("transform-once", [](V &v) { v.transform_every_frame = false; });
    // Before issues 15 and 17: the float MVP, RGBA32F cleared, the fallback compiled in.
    add("before", [](V &v) {
        v.host_transform = false;
        v.target = V::Target::rgba32f;
        v.force_exact_fallback = true;
    });
    add(
        "lp-threads-1", [](V &) {}, 1);
    add(
        "lp-threads-3", [](V &) {}, 3);
    add(
        "lp-threads-4", [](V &) {}, 4);
    return out;
}

std::vector<std::string> split(const std::string &s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    for (std::string t; std::getline(ss, t, ',');)
        if (!t.empty()) out.push_back(t);
    return out;
}

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

sb::vk::Pipeline pipeline_from(const std::string &s) {
    if (s == "gouraud") return sb::vk::Pipeline::gouraud;
    if (s == "phong") return sb::vk::Pipeline::phong;
    if (s == "ea") return sb::vk::Pipeline::ea;
    if (s == "bare") return sb::vk::Pipeline::bare;
    std::fprintf(stderr, "vk_variants: unknown pipeline %s\n", s.c_str());
    std::exit(2);
}

} // namespace

int main(int argc, char **argv) {
    std::string scene_path, csv_path, sizes = "256,1024,2048", pipelines = "gouraud,phong", wanted;
    int frames = 20, warmup = 3;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto next = [&]() -> std::string {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "%s needs a value\n", a.c_str());
                std::exit(2);
            }
            return argv[++i];
        };
        if (a == "--scene") scene_path = next();
        else if (a == "--sizes") sizes = next();
        else if (a == "--pipelines") pipelines = next();
        else if (a == "--variants") wanted = next();
        else if (a == "--frames") frames = std::atoi(next().c_str());
        else if (a == "--warmup") warmup = std::atoi(next().c_str());
        else if (a == "--csv") csv_path = next();
        else {
            std::fprintf(stderr,
                         "usage: vk_variants --scene FILE [--sizes 256,1024,2048] [--pipelines gouraud,phong]\n"
                         "       [--variants default,gpu-transform,...] [--frames N] [--warmup N] [--csv FILE]\n"
                         "variants:");
            for (const Named &n : all_variants()) std::fprintf(stderr, " %s", n.name.c_str());
            std::fprintf(stderr, "\n");
            return 2;
        }
    }
    if (scene_path.empty()) {
        std::fprintf(stderr, "vk_variants: --scene FILE is required\n");
        return 2;
    }
    const char *lp_env = std::getenv("LP_NUM_THREADS");
    std::string lp_at_start = lp_env ? lp_env : "unset";
    std::vector<std::string> names = split(wanted);
    std::vector<Named> variants;
    // heap-trim changes the process's heap, not one renderer's: its frames would make the
    // next variant's fault its memory in again (pipelines/vulkan/README.md, "Peer
    // parity"), so it runs only alone, and the default list leaves it out.
    auto trims = [](const Named &n) { return n.v.heap_trim; };
    if (names.empty())
        for (const Named &n : all_variants())
            if (!trims(n)) variants.push_back(n);
    for (const std::string &name : names) {
        bool found = false;
        for (const Named &n : all_variants())
            if (n.name == name) variants.push_back(n), found = true;
        if (!found) {
            std::fprintf(stderr, "vk_variants: unknown variant %s\n", name.c_str());
            return 2;
        }
    }
    if (variants.size() > 1 && std::any_of(variants.begin(), variants.end(), trims)) {
        std::fprintf(stderr, "vk_variants: heap-trim changes the whole process's heap and runs only alone "
                             "(--variants heap-trim, in a process of its own)\n");
        return 2;
    }
    FILE *csv = csv_path.empty() ? nullptr : std::fopen(csv_path.c_str(), "w");
    if (csv) std::fprintf(csv, "size,pipeline,variant,frame,warmup,host_ms,gpu_ms,transform_ms\n");
    try {
        // The default context first, before any LP_NUM_THREADS is set.
        std::unique_ptr<sb::vk::Context> base = sb::vk::create_context({});
        std::vector<std::unique_ptr<sb::vk::Context>> extra;
        std::vector<sb::vk::Context *> ctx_of;
        for (const Named &n : variants) {
            if (n.threads == 0) {
                ctx_of.push_back(base.get());
                continue;
            }
            sb::vk::DeviceOptions o;
            o.threads = n.threads;
            extra.push_back(sb::vk::create_context(o));
            ctx_of.push_back(extra.back().get());
        }
        sb::vk::DeviceInfo d = sb::vk::device_info(*base);
        std::fprintf(stderr, "%s, %s; default LP_NUM_THREADS=%s; %s\n", d.name.c_str(), d.driver_info.c_str(),
                     lp_at_start.c_str(), sb::vk::shader_cache_state().c_str());
        for (const std::string &size_s : split(sizes)) {
            int size = std::atoi(size_s.c_str());
            sb::SceneOptions opt;
            opt.width = opt.height = size;
            sb::Scene scene = sb::load_scene(scene_path, opt);
            for (const std::string &pname : split(pipelines)) {
                sb::vk::Pipeline p = pipeline_from(pname);
                std::vector<std::unique_ptr<sb::vk::Renderer>> r;
                for (size_t k = 0; k < variants.size(); ++k)
                    r.push_back(std::make_unique<sb::vk::Renderer>(*ctx_of[k], scene.desc, p, size, size, false,
                                                                   variants[k].v));
                std::vector<std::vector<double>> host(r.size()), gpu(r.size()), ratio(r.size()), xf(r.size());
                for (int f = 0; f < warmup + frames; ++f) {
                    std::vector<double> round(r.size());
                    for (size_t j = 0; j < r.size(); ++j) {
                        size_t k = (j + size_t(f)) % r.size(); // rotate who goes first
                        sb::vk::FrameTiming t = r[k]->draw();
                        round[k] = t.host_ms;
                        if (csv)
                            std::fprintf(csv, "%d,%s,%s,%d,%d,%.4f,%.4f,%.4f\n", size, pname.c_str(),
                                         variants[k].name.c_str(), f, f < warmup, t.host_ms, t.gpu_ms, t.transform_ms);
                        if (f >= warmup) {
                            host[k].push_back(t.host_ms);
                            gpu[k].push_back(t.gpu_ms);
                            xf[k].push_back(t.transform_ms);
                        }
                    }
                    if (f >= warmup)
                        for (size_t k = 0; k < r.size(); ++k) ratio[k].push_back(round[k] / round[0]);
                }
                std::fprintf(stderr, "\n%s %dx%d, %zu triangles, %d frames (+%d warm-up), exact fallback %s\n",
                             pname.c_str(), size, size, r[0]->triangles(), frames, warmup,
                             r[0]->exact_fallback() ? "on" : "off");
                std::fprintf(stderr, "%-16s %10s %10s %10s %10s %10s\n", "variant", "host(med)", "host(min)",
                             "gpu(med)", "xform(med)", "/first");
                for (size_t k = 0; k < r.size(); ++k)
                    std::fprintf(stderr, "%-16s %10.3f %10.3f %10.3f %10.3f %10.3f\n", variants[k].name.c_str(),
                                 median(host[k]), *std::min_element(host[k].begin(), host[k].end()), median(gpu[k]),
                                 median(xf[k]), median(ratio[k]));
            }
        }
    } catch (const sb::vk::Failure &f) {
        std::fprintf(stderr, "%s\n", f.what());
        return f.exit_code;
    } catch (const sb::InputError &e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
    }
    if (csv) std::fclose(csv);
    return 0;
}
