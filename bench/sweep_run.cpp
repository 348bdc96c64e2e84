// The cell loop: scene × level × resolution × backend × threads × interpolant. Each
// cell's rows are kept in memory and appended when the cell ends (timings, errors, then
// summary), so a killed run loses at most the cell in progress.
#include "sweep_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sys/stat.h>

#include <nlohmann/json.hpp>

#include "image_io.hpp"
#include "mesh_errors.hpp"
#include "runner.hpp"
#include "scene.hpp"
#include "sweep_csv.hpp"
#include "sweep_meta.hpp"
#include "sweep_metrics.hpp"
#include "sweep_progress.hpp"

namespace sb {

const char *const kCellColumns[] = {"backend", "device", "interp", "scene", "mesh_level", "width", "height", "threads"};

namespace {

struct Interrupted {};

CsvRow with_cells(std::initializer_list<const char *> extra) {
    CsvRow h{"schema_version"};
    for (const char *c : kCellColumns) h.push_back(c);
    for (const char *c : extra) h.push_back(c);
    return h;
}

const CsvRow kTimingsHeader = with_cells({"triangles", "frame", "warmup", "ms", "gpu_ms", "error"});
const CsvRow kSummaryHeader = with_cells({"triangles", "frames", "ms_median", "ms_min", "ms_p90", "spread_p90_min",
                                          "mpix_per_s", "mtri_per_s", "gpu_ms_median", "loop_overhead_pct", "error"});
const CsvRow kErrorsHeader = with_cells({"triangles", "reference", "covered_px", "skipped_px", "coverage_mismatch_px",
                                         "nonfinite_px", "rmse", "max_abs", "psnr_db", "mean_angle_deg", "max_angle_deg",
                                         "over_1lsb_pct", "error"});

std::string num(double v, int digits = 6) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    if (std::isnan(v)) return "";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

// numpy's default (linear) percentile of sorted values.
double percentile(const std::vector<double> &sorted, double q) {
    if (sorted.empty()) return NAN;
    double pos = q * double(sorted.size() - 1);
    size_t lo = size_t(std::floor(pos)), hi = std::min(lo + 1, sorted.size() - 1);
    return sorted[lo] + (pos - double(lo)) * (sorted[hi] - sorted[lo]);
}

struct Cell {
    std::string backend, device, interp, scene, level; // level "" without a generator
    int width = 0, height = 0, threads = 0;

    CsvRow columns() const {
        return {"1", backend, device, interp, scene, level, std::to_string(width), std::to_string(height),
                std::to_string(threads)};
    }
    std::string label() const {
        return backend + " " + interp + " " + scene + " L" + (level.empty() ? "none" : level) + " " +
               std::to_string(width) + "x" + std::to_string(height) + " t" + std::to_string(threads);
    }
};

// A cell's identity for --resume: the cell columns without `device`, which a Vulkan run
// knows only once its device is made (one device per backend in a run).
std::string key_of(const CsvRow &r) { // r: a table row (schema_version first)
    return r[1] + "|" + r[3] + "|" + r[4] + "|" + r[5] + "|" + r[6] + "|" + r[7] + "|" + r[8];
}
std::string key_of(const Cell &c) { return key_of(c.columns()); }

bool is_vulkan(const std::string &backend) { return backend != "soft"; }

std::string image_stem(const std::string &what, const Cell &c) {
    return what + "_" + c.scene + "_L" + (c.level.empty() ? "none" : c.level) + "_" + std::to_string(c.width) + "x" +
           std::to_string(c.height);
}

void write_shade_npy(const std::string &path, const std::vector<float> &v, int w, int h) {
    write_npy(path, v.data(), {size_t(h), size_t(w)});
}

class Sweep {
  public:
    Sweep(const SweepConfig &c, const SweepOptions &o, volatile std::sig_atomic_t *stop)
        : cfg_(c), opt_(o), stop_(stop), timings_(o.out_dir + "/timings.csv", kTimingsHeader),
          summary_(o.out_dir + "/summary.csv", kSummaryHeader), errors_(o.out_dir + "/errors.csv", kErrorsHeader) {}

    int run();

  private:
    bool owns(const std::string &backend, int threads) const {
        switch (opt_.part) {
        case SweepPart::all: return true;
        case SweepPart::soft_only: return !is_vulkan(backend);
        case SweepPart::vulkan_only: return is_vulkan(backend) && threads == opt_.vk_threads;
        }
        return false;
    }
    // Cells of one scene level and resolution that this process runs, in order.
    std::vector<Cell> cells_of(const SweepScene &s, const std::string &level, int w, int h) const;
    void prepare_tables();
    void run_cell(Cell &cell, const Scene *scene, const std::string &load_error, size_t scene_index);
    const Image &reference(const std::string &name, const Scene &scene, const Cell &cell, size_t scene_index);
    const SaveImages *save_rule(const Cell &c) const;
    std::string images_dir();
    void check_stop() const {
        if (*stop_) throw Interrupted{};
    }

    const SweepConfig &cfg_;
    SweepOptions opt_;
    volatile std::sig_atomic_t *stop_;
    CsvTable timings_, summary_, errors_;
    std::set<std::string> done_;     // keys with a summary row
    std::set<std::string> present_;  // keys with a row in any table
    Backends backends_;
    std::string vk_device_;          // from meta.json, for rows of Vulkan cells that fail early
    // References of the current scene level and resolution; `exact` per scene and size
    // (it does not depend on the mesh level).
    std::map<std::string, Image> refs_;
    std::map<std::tuple<size_t, int, int>, Image> exact_;
    std::set<std::string> saved_refs_;
    int failed_ = 0;
};

std::vector<Cell> Sweep::cells_of(const SweepScene &s, const std::string &level, int w, int h) const {
    std::vector<Cell> out;
    for (const std::string &b : cfg_.backends)
        for (int t : cfg_.threads) {
            if (!owns(b, t)) continue;
            for (const std::string &i : cfg_.interps) {
                if (is_vulkan(b) && i == "ea-direct") continue; // soft only (SPEC §3): not a cell
                Cell c;
                c.backend = b;
                c.device = is_vulkan(b) ? vk_device_ : "cpu";
                c.interp = i;
                c.scene = s.name;
                c.level = level;
                c.width = w;
                c.height = h;
                c.threads = t;
                out.push_back(c);
            }
        }
    return out;
}

void Sweep::prepare_tables() {
    bool fresh = !opt_.resume || !sweep_started(opt_.out_dir);
    if (fresh) {
        for (const CsvTable *t : {&timings_, &summary_, &errors_}) t->create();
        return;
    }
    for (const CsvTable *t : {&timings_, &summary_, &errors_}) {
        // Killed between meta.json and the tables' headers: start the table afresh.
        std::ifstream probe(t->path());
        std::string first;
        if (!probe || !std::getline(probe, first) || probe.eof()) {
            t->create();
            continue;
        }
        if (t->repair()) std::fprintf(stderr, "sweep: %s: removed a torn last line\n", t->path().c_str());
    }
    for (const CsvRow &r : summary_.read()) done_.insert(key_of(r));
    for (const CsvTable *t : {&timings_, &errors_})
        for (const CsvRow &r : t->read()) present_.insert(key_of(r));
    // A cell with a summary row but missing elsewhere cannot come from this writer's order
    // (timings, errors, summary); treat it as unfinished all the same.
    std::set<std::string> timed;
    for (const CsvRow &r : timings_.read()) timed.insert(key_of(r));
    std::set<std::string> erred;
    for (const CsvRow &r : errors_.read()) erred.insert(key_of(r));
    for (auto it = done_.begin(); it != done_.end();) {
        if (!timed.count(*it) || !erred.count(*it)) {
            present_.insert(*it);
            it = done_.erase(it);
        } else {
            ++it;
        }
    }
}

const SaveImages *Sweep::save_rule(const Cell &c) const {
    for (const SaveImages &s : cfg_.save_images) {
        if (s.scene != c.scene) continue;
        if (s.level && (c.level.empty() || std::to_string(*s.level) != c.level)) continue;
        if (s.width && *s.width != c.width) continue;
        if (s.height && *s.height != c.height) continue;
        return &s;
    }
    return nullptr;
}

std::string Sweep::images_dir() {
    std::string d = opt_.out_dir + "/images";
    ::mkdir(d.c_str(), 0755);
    return d;
}

const Image &Sweep::reference(const std::string &name, const Scene &scene, const Cell &cell, size_t scene_index) {
    const Image *img = nullptr;
    if (name == "exact") {
        auto key = std::make_tuple(scene_index, cell.width, cell.height);
        auto it = exact_.find(key);
        if (it == exact_.end()) it = exact_.emplace(key, render_exact(scene, cell.width, cell.height)).first;
        img = &it->second;
    } else {
        auto it = refs_.find(name);
        if (it == refs_.end()) {
            sb_interp ri = name == "ea-direct" ? SB_INTERP_EA_DIRECT : SB_INTERP_PHONG_F64;
            it = refs_.emplace(name, render_soft_reference(scene, ri, cell.width, cell.height)).first;
        }
        img = &it->second;
    }
    if (save_rule(cell)) {
        std::string stem = images_dir() + "/" + image_stem("ref_" + name, cell);
        if (saved_refs_.insert(stem).second) write_render_outputs(stem, *img, false);
    }
    return *img;
}

void Sweep::run_cell(Cell &cell, const Scene *scene, const std::string &load_error, size_t scene_index) {
    std::vector<std::string> refs;
    if (scene && has_exact_reference(*scene)) refs.push_back("exact");
    if (!(cell.backend == "soft" && cell.interp == "ea-direct")) refs.push_back("ea-direct");
    refs.push_back("phong-f64");

    std::vector<CsvRow> trows, erows;
    CsvRow srow;
    std::string tris = scene ? std::to_string(scene->triangle_count()) : "";
    std::string err = load_error;
    std::vector<FrameTime> times;
    double loop_ms = 0;
    std::unique_ptr<Runner> runner;
    sb_interp interp = sb_interp_from_name(cell.interp.c_str());
    if (err.empty()) {
        try {
            BackendChoice ch;
            ch.backend = cell.backend;
            ch.device = cfg_.device;
            ch.threads = cell.threads;
            runner = backends_.make(ch, *scene, interp, cell.width, cell.height);
            cell.device = runner->device();
            tris = std::to_string(runner->triangles());
            for (int f = 0; f < cfg_.warmup; ++f) {
                check_stop();
                times.push_back(runner->frame());
            }
            auto t0 = std::chrono::steady_clock::now();
            for (int f = 0; f < cfg_.frames; ++f) {
                if (*stop_) throw Interrupted{};
                times.push_back(runner->frame());
            }
            loop_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        } catch (const Interrupted &) {
            throw;
        } catch (const std::exception &e) {
            err = e.what();
            times.clear();
        }
    }
    if (cell.device.empty()) cell.device = is_vulkan(cell.backend) ? backends_.vulkan_device() : "cpu";
    if (cell.device.empty()) cell.device = vk_device_;
    CsvRow cols = cell.columns();
    auto row = [&](std::initializer_list<std::string> extra) {
        CsvRow r = cols;
        r.insert(r.end(), extra);
        return r;
    };

    if (!err.empty()) {
        trows.push_back(row({tris, "0", "0", "", "", err}));
        srow = row({tris, "0", "", "", "", "", "", "", "", "", err});
        for (const std::string &ref : refs)
            erows.push_back(row({tris, ref, "", "", "", "", "", "", "", "", "", "", err}));
    } else {
        std::vector<double> ms, gpu;
        double sum_ms = 0;
        for (size_t f = 0; f < times.size(); ++f) {
            bool warm = int(f) < cfg_.warmup;
            trows.push_back(row({tris, std::to_string(f), warm ? "1" : "0", num(times[f].ms),
                                 times[f].gpu_ms >= 0 ? num(times[f].gpu_ms) : "", ""}));
            if (warm) continue;
            ms.push_back(times[f].ms);
            sum_ms += times[f].ms;
            if (times[f].gpu_ms >= 0) gpu.push_back(times[f].gpu_ms);
        }
        std::sort(ms.begin(), ms.end());
        std::sort(gpu.begin(), gpu.end());
        double med = percentile(ms, 0.5), mn = ms.front(), p90 = percentile(ms, 0.9);
        double ntri = double(runner->triangles());
        srow = row({tris, std::to_string(ms.size()), num(med), num(mn), num(p90), num(p90 / mn),
                    num(double(cell.width) * cell.height / med / 1e3), num(ntri / med / 1e3),
                    gpu.empty() ? "" : num(percentile(gpu, 0.5)), num(100.0 * (loop_ms - sum_ms) / loop_ms, 4), ""});

        // Outside the timed region: readback, references, metrics.
        const SaveImages *save = save_rule(cell);
        std::optional<Image> img;
        std::string read_err;
        try {
            img = runner->read(interp != SB_INTERP_GOURAUD);
            if (save)
                write_render_outputs(images_dir() + "/" + image_stem(cell.backend + "_" + cell.interp, cell), *img, false);
        } catch (const std::exception &e) {
            read_err = std::string("readback: ") + e.what();
        }
        for (const std::string &ref : refs) {
            check_stop();
            std::string e = read_err;
            Metrics m;
            if (e.empty()) {
                try {
                    const Image &ri = reference(ref, *scene, cell, scene_index);
                    std::vector<float> diff;
                    bool want_diff = save && save->diff;
                    m = compare_images(*img, ri, interp != SB_INTERP_GOURAUD, want_diff ? &diff : nullptr);
                    if (want_diff)
                        write_shade_npy(images_dir() + "/" +
                                            image_stem("diff_" + cell.backend + "_" + cell.interp + "_vs_" + ref, cell) + ".npy",
                                        diff, cell.width, cell.height);
                    if (m.covered_px == 0) e = "no pixel is covered by both the cell and the reference";
                } catch (const Interrupted &) {
                    throw;
                } catch (const std::exception &x) {
                    e = std::string("reference ") + ref + ": " + x.what();
                }
            }
            if (!e.empty()) {
                erows.push_back(row({tris, ref, e.rfind("no pixel", 0) == 0 ? "0" : "", "", "", "", "", "", "", "", "", "", e}));
                continue;
            }
            erows.push_back(row({tris, ref, std::to_string(m.covered_px), std::to_string(m.skipped_px),
                                 std::to_string(m.coverage_mismatch_px), std::to_string(m.nonfinite_px), num(m.rmse, 8),
                                 num(m.max_abs, 8), num(m.psnr_db, 8), m.mean_angle_deg ? num(*m.mean_angle_deg, 8) : "",
                                 m.max_angle_deg ? num(*m.max_angle_deg, 8) : "", num(m.over_1lsb_pct, 8), ""}));
        }
        if (!read_err.empty()) err = read_err;
    }
    check_stop(); // an interrupt during the metrics still abandons the cell whole

    std::string key = key_of(cell);
    if (present_.count(key)) { // rows of an unfinished earlier attempt
        auto drop = [&](const CsvRow &r) { return key_of(r) == key; };
        timings_.remove_if(drop);
        errors_.remove_if(drop);
        summary_.remove_if(drop);
        present_.erase(key);
    }
    timings_.append(trows);
    errors_.append(erows);
    summary_.append({srow}); // last: marks the cell finished
    done_.insert(key);
    if (!err.empty()) ++failed_;
}

int Sweep::run() {
    prepare_tables();
    {
        std::ifstream in(opt_.out_dir + "/meta.json");
        nlohmann::json m = nlohmann::json::parse(in, nullptr, false);
        if (m.is_object() && m.contains("vulkan_device") && m["vulkan_device"].is_string())
            vk_device_ = m["vulkan_device"].get<std::string>();
    }
    // Count the cells to run, for the progress line.
    int total = 0;
    for (const SweepScene &s : cfg_.scenes) {
        if (!s.skipped.empty()) continue;
        std::vector<std::string> levels;
        if (s.levels.empty()) levels.push_back(s.file_level ? std::to_string(*s.file_level) : "");
        for (int l : s.levels) levels.push_back(std::to_string(l));
        for (const std::string &l : levels)
            for (auto [w, h] : cfg_.resolutions)
                for (const Cell &c : cells_of(s, l, w, h)) total += !done_.count(key_of(c));
    }
    Progress progress(total);
    int ran = 0;
    try {
        for (size_t si = 0; si < cfg_.scenes.size(); ++si) {
            const SweepScene &s = cfg_.scenes[si];
            if (!s.skipped.empty()) {
                if (opt_.part != SweepPart::vulkan_only)
                    progress.message("sweep: skipping scene '" + s.name + "': " + s.skipped);
                continue;
            }
            std::vector<std::optional<int>> levels;
            if (s.levels.empty()) levels.push_back(std::nullopt);
            for (int l : s.levels) levels.push_back(l);
            for (const std::optional<int> &lv : levels) {
                std::string level = lv ? std::to_string(*lv) : s.file_level ? std::to_string(*s.file_level) : "";
                std::optional<Scene> scene;
                std::string load_error;
                bool skipped = false;
                for (auto [w, h] : cfg_.resolutions) {
                    std::vector<Cell> cells = cells_of(s, level, w, h);
                    bool any = false;
                    for (const Cell &c : cells) any |= !done_.count(key_of(c));
                    if (!any || skipped) continue;
                    if (!scene && load_error.empty()) {
                        try {
                            SceneOptions so;
                            so.level = lv;
                            so.width = w;
                            so.height = h;
                            scene = load_scene(s.file, so);
                        } catch (const MissingModel &e) {
                            progress.message(std::string("sweep: skipping scene '") + s.name + "': " + e.what());
                            skipped = true;
                            continue;
                        } catch (const std::exception &e) {
                            load_error = e.what();
                            progress.message("sweep: scene '" + s.name + "' failed to load: " + load_error);
                        }
                    }
                    if (scene) set_viewport_aspect(*scene, w, h);
                    refs_.clear();
                    for (Cell &c : cells) {
                        if (done_.count(key_of(c))) continue;
                        progress.start_cell(ran, c.label());
                        run_cell(c, scene ? &*scene : nullptr, load_error, si);
                        ++ran;
                    }
                }
                refs_.clear();
            }
            for (auto it = exact_.begin(); it != exact_.end();)
                it = std::get<0>(it->first) == si ? exact_.erase(it) : std::next(it);
        }
    } catch (const Interrupted &) {
        progress.message("sweep: interrupted; the tables hold every finished cell (continue with --resume)");
        return 1;
    }
    progress.finish(ran, failed_);
    return 0;
}

} // namespace

bool sweep_started(const std::string &out_dir) {
    struct stat st;
    return ::stat((out_dir + "/meta.json").c_str(), &st) == 0;
}

int run_sweep(const SweepConfig &config, const SweepOptions &options, volatile std::sig_atomic_t *stop) {
    Sweep s(config, options, stop);
    return s.run();
}

} // namespace sb
