// The rounds of a comparison. In round r the cells run in config order; cell i runs the
// baseline first when r + i is even, else the candidate, so consecutive cells alternate
// (AB BA AB ...) and so does each cell from round to round: drift, heat and other
// processes' load fall on both sides alike. A pair's rows are committed when both sides
// have run it (compare_tables.hpp).
//
// Worker restarts: a worker process carries an offset of its own (lavapipe: where the JIT
// put the code, the memory layout, which core its threads share), the same for every
// round it serves, so rounds served by one pair of workers cannot show it and a t-test
// over them takes it for an effect (GATE.md). With restart_every = K, both sides' workers
// are started afresh before the first pair of each block of K rounds (rounds K*b ...
// K*b + K - 1), so the offset varies from block to block and enters the rounds' variance.
#include "compare_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <unistd.h>

#include "compare_rows.hpp"
#include "compare_tables.hpp"
#include "runner.hpp"
#include "sweep_errors.hpp"
#include "sweep_interrupt.hpp"
#include "sweep_meta.hpp"

namespace sb {

std::vector<PlannedCell> plan_cells(const SweepConfig &cfg) {
    std::vector<PlannedCell> out;
    for (size_t si = 0; si < cfg.scenes.size(); ++si) {
        const SweepScene &s = cfg.scenes[si];
        if (!s.skipped.empty()) continue;
        std::vector<std::optional<int>> levels;
        if (s.levels.empty()) levels.push_back(std::nullopt);
        for (int l : s.levels) levels.push_back(l);
        for (const std::optional<int> &lv : levels) {
            std::string level = lv ? std::to_string(*lv) : s.file_level ? std::to_string(*s.file_level) : "";
            for (auto [w, h] : cfg.resolutions)
                for (const std::string &b : cfg.backends)
                    for (int t : cfg.threads)
                        for (const std::string &i : cfg.interps) {
                            if (b != "soft" && i == "ea-direct") continue; // soft only (SPEC §3)
                            PlannedCell pc;
                            pc.cell.backend = b;
                            pc.cell.device = b == "soft" ? "cpu" : "";
                            pc.cell.interp = i;
                            pc.cell.scene = s.name;
                            pc.cell.level = level;
                            pc.cell.width = w;
                            pc.cell.height = h;
                            pc.cell.threads = t;
                            pc.scene_file = s.file;
                            pc.scene_index = si;
                            pc.level = lv;
                            out.push_back(pc);
                        }
        }
    }
    return out;
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string mmss(double s) {
    long t = long(s + 0.5);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
    return buf;
}

// What one side's run of a cell gave.
struct SideRun {
    bool ok = false;
    std::string error, device;
    std::optional<size_t> triangles;
    std::vector<CompareTimingRow> rows;
    std::vector<CsvRow> error_rows;
    std::optional<double> stat; // the fastest timed frame's ms, or mean instructions per frame
};

class Compare {
public:
    Compare(const SweepConfig &c, const CompareOptions &o, nlohmann::json &meta, volatile std::sig_atomic_t *stop)
        : cfg_(c), opt_(o), meta_(meta), stop_(stop), tables_(o.out_dir), cells_(plan_cells(c)) {
        log_ratios_.resize(cells_.size());
        failed_.assign(cells_.size(), false);
        pair_s_.assign(cells_.size(), 0.0);
        instructions_ = o.measure == "instructions";
    }
    int run();

private:
    void start_workers(int round);
    void workers_for(int round);
    SideRun run_side(size_t i, int side, int round, bool errors);
    void warm_side(size_t i, int side);
    nlohmann::json run_request(const PlannedCell &pc, int warmup, int frames, bool errors, bool warm = false) const;
    std::map<std::pair<size_t, int>, double> fastest_; // (cell, side): its last round's fastest timed frame, ms
    void run_pair(size_t i, int round);
    void error_pass();
    void seed(const std::vector<CsvRow> &pairs, const CsvRow &header);
    std::vector<bool> open_cells() const;
    void progress(int round, size_t i, int done_pairs, bool force_line);

    const SweepConfig &cfg_;
    CompareOptions opt_;
    nlohmann::json &meta_;
    volatile std::sig_atomic_t *stop_;
    CompareTables tables_;
    std::vector<PlannedCell> cells_;
    std::map<std::pair<int, int>, std::unique_ptr<WorkerProcess>> workers_; // (side, threads)
    std::vector<CellPairs> log_ratios_;
    std::vector<bool> failed_;
    std::vector<double> pair_s_;
    bool instructions_ = false;
    bool tty_ = ::isatty(2);
    Clock::time_point t0_ = Clock::now();
    int pairs_run_ = 0;
    int block_ = -1;        // the block of rounds the running workers serve
    int worker_starts_ = 0; // worker processes started by this invocation
};

// Starts both sides' workers (stopping any running ones first) and records each start in
// meta.json's compare.worker_starts (round: the first round they serve; -1: the error pass).
void Compare::start_workers(int round) {
    workers_.clear(); // EOF, a short wait, SIGKILL: the old processes are gone before the new start
    std::vector<int> threads;
    for (const PlannedCell &pc : cells_)
        if (std::find(threads.begin(), threads.end(), pc.cell.threads) == threads.end())
            threads.push_back(pc.cell.threads);
    WorkerLaunch launch;
    launch.measure = opt_.measure;
    launch.log_dir = opt_.out_dir + "/workers";
    launch.timeout_s = instructions_ ? 3600 : 900;
    for (int s = 0; s < 2; ++s) {
        nlohmann::json list = nlohmann::json::array();
        for (int t : threads) {
            auto w = std::make_unique<WorkerProcess>(opt_.sides[s], t, launch, stop_);
            list.push_back({{"threads", t}, {"hello", w->hello()}, {"stderr", w->stderr_path()}});
            if (!meta_["compare"].contains("worker_starts"))
                meta_["compare"]["worker_starts"] = nlohmann::json::array();
            meta_["compare"]["worker_starts"].push_back(
                {{"side", kSides[s]}, {"threads", t}, {"round", round}, {"pid", int(w->pid())}});
            workers_[{s, t}] = std::move(w);
            ++worker_starts_;
        }
        meta_["sides"][kSides[s]]["workers"] = list;
    }
    write_json_file(opt_.out_dir + "/meta.json", meta_);
}

// The workers for a pair of `round`: the running ones if they serve its block, else new ones.
void Compare::workers_for(int round) {
    int block = opt_.restart_every > 0 ? round / opt_.restart_every : 0;
    if (!workers_.empty() && block == block_) return;
    start_workers(round);
    block_ = block;
}

// A side's first frames after the other side's run are not yet steady: caches, TLB and
// the core's clock were the other process's. A soft frame of 0.15 ms steady took 0.38,
// 0.22, 0.18, 0.17, 0.16 ms in turn, and with one warm-up frame the side that ran just
// after the other build's longest cell read up to 2x slow, so a code-identical gouraud
// cell failed the gate in 13 of 16 runs at 512x512 (tests/scripts/test_compare.py,
// 2026-12-24; 0 of 8 with 30 warm-up frames). So in a time comparison each side first runs
// untimed frames worth at least kWarmMs (at most kWarmFramesMax), then the config's
// warm-up and timed frames; frames of kWarmMs or more get none. Under --measure
// instructions the counts are exact and nothing is warmed.
constexpr double kWarmMs = 5.0;
constexpr int kWarmFramesMax = 500;

// A worker's request for cell pc's frames. "warm" marks the untimed ones of warm_side (a
// worker ignores it; logs and tests tell the requests apart by it).
nlohmann::json Compare::run_request(const PlannedCell &pc, int warmup, int frames, bool errors, bool warm) const {
    return {{"op", "run"},
            {"warm", warm},
            {"backend", pc.cell.backend},
            {"device", cfg_.device},
            {"interp", pc.cell.interp},
            {"scene_file", pc.scene_file},
            {"scene_index", pc.scene_index},
            {"level", pc.level ? nlohmann::json(*pc.level) : nlohmann::json()},
            {"width", pc.cell.width},
            {"height", pc.cell.height},
            {"threads", pc.cell.threads},
            {"warmup", warmup},
            {"frames", frames},
            {"errors", errors}};
}

// Untimed frames of cell i on `side`, before its timed ones. Their number comes from the
// side's fastest frame of this cell in its last round, or in round 0 from one frame timed
// here. A failure is left to the timed request, which reports it.
void Compare::warm_side(size_t i, int side) {
    const PlannedCell &pc = cells_[i];
    WorkerProcess &w = *workers_.at({side, pc.cell.threads});
    auto known = fastest_.find({i, side});
    double t = known != fastest_.end() ? known->second : 0.0;
    if (!(t > 0.0)) {
        nlohmann::json rep = w.request(run_request(pc, 0, 1, false, true), "warming up " + pc.cell.label());
        const nlohmann::json ms =
            rep.is_object() && rep.value("ok", false) ? rep.value("ms", nlohmann::json()) : nlohmann::json();
        if (!ms.is_array() || ms.empty() || !ms[0].is_number()) return;
        t = ms[0].get<double>();
    }
    if (!(t > 0.0) || t >= kWarmMs) return;
    int n = int(std::min(double(kWarmFramesMax), std::ceil(kWarmMs / t)));
    w.request(run_request(pc, 0, n, false, true), "warming up " + pc.cell.label());
}

SideRun Compare::run_side(size_t i, int side, int round, bool errors) {
    const PlannedCell &pc = cells_[i];
    if (!errors && !instructions_) warm_side(i, side);
    nlohmann::json req = run_request(pc, cfg_.warmup, cfg_.frames, errors);
    WorkerProcess &w = *workers_.at({side, pc.cell.threads});
    nlohmann::json rep = w.request(req, (errors ? "computing the errors of " : "running ") + pc.cell.label());
    SideRun r;
    Cell cell = pc.cell;
    if (!rep.is_object() || !rep.value("ok", false)) {
        r.error = std::string(kSides[side]) + ": " +
                  (rep.is_object() ? rep.value("error", std::string("no answer")) : std::string("bad answer"));
        CompareTimingRow t;
        t.cell = cell;
        t.side = kSides[side];
        t.round = round;
        t.error = r.error;
        r.rows.push_back(t);
        if (errors)
            for (const ErrorRow &e : failed_error_rows(cell, std::nullopt, references_for(cell, nullptr), r.error)) {
                CompareErrorRow ce{kSides[side], e};
                r.error_rows.push_back(fields_of(ce));
            }
        return r;
    }
    r.ok = true;
    r.device = rep.value("device", cell.device);
    cell.device = r.device;
    if (rep.contains("triangles") && rep["triangles"].is_number_unsigned())
        r.triangles = rep["triangles"].get<size_t>();
    int warm = rep.value("warmup", 0);
    const nlohmann::json ms = rep.value("ms", nlohmann::json::array());
    const nlohmann::json gpu = rep.value("gpu_ms", nlohmann::json());
    const nlohmann::json ir = rep.value("instructions", nlohmann::json());
    std::vector<double> timed;
    double ir_sum = 0;
    size_t ir_n = 0;
    for (size_t f = 0; f < ms.size(); ++f) {
        CompareTimingRow t;
        t.cell = cell;
        t.side = kSides[side];
        t.round = round;
        t.triangles = r.triangles;
        t.frame = f;
        t.warmup = int(f) < warm;
        t.ms = ms[f].get<double>();
        if (gpu.is_array() && f < gpu.size() && gpu[f].is_number()) t.gpu_ms = gpu[f].get<double>();
        if (ir.is_array() && int(f) >= warm && size_t(int(f) - warm) < ir.size()) {
            t.instructions = ir[size_t(int(f) - warm)].get<uint64_t>();
            ir_sum += double(*t.instructions);
            ++ir_n;
        }
        if (!t.warmup) timed.push_back(*t.ms);
        r.rows.push_back(t);
    }
    if (instructions_) {
        if (ir_n) r.stat = ir_sum / double(ir_n);
    } else if (!timed.empty()) {
        // Another process can only slow a frame down: the fastest is the steadiest.
        r.stat = *std::min_element(timed.begin(), timed.end());
        fastest_[{i, side}] = *r.stat;
    }
    if (errors && rep.contains("error_columns") && rep.contains("error_rows")) {
        // By column name, so a worker of another version may add or lack columns.
        std::vector<std::string> cols = rep["error_columns"].get<std::vector<std::string>>();
        CsvRow header = header_of<CompareErrorRow>();
        CsvRow cell_cols;
        cell.visit([&](const char *name, const std::string &) { cell_cols.emplace_back(name); });
        for (const nlohmann::json &jr : rep["error_rows"]) {
            std::map<std::string, std::string> by;
            for (size_t k = 0; k < cols.size() && k < jr.size(); ++k) by[cols[k]] = jr[k].get<std::string>();
            CompareErrorRow base{kSides[side], ErrorRow{}};
            base.row.cell = cell;
            CsvRow ours = fields_of(base); // the cell columns and side as this run names them
            for (size_t k = 0; k < header.size(); ++k) {
                bool is_cell = std::find(cell_cols.begin(), cell_cols.end(), header[k]) != cell_cols.end();
                if (!is_cell && header[k] != "side") ours[k] = by.count(header[k]) ? by[header[k]] : "";
            }
            r.error_rows.push_back(ours);
        }
    }
    return r;
}

void Compare::run_pair(size_t i, int round) {
    workers_for(round);
    auto t0 = Clock::now();
    int first = (round + int(i)) % 2 == 0 ? 0 : 1;
    SideRun runs[2];
    runs[first] = run_side(i, first, round, false);
    check_stop(stop_);
    runs[1 - first] = run_side(i, 1 - first, round, false);
    check_stop(stop_);

    PairRow pair;
    pair.cell = cells_[i].cell;
    pair.round = round;
    pair.first = kSides[first];
    pair.baseline_stat = runs[0].stat;
    pair.candidate_stat = runs[1].stat;
    if (!runs[0].ok || !runs[1].ok) {
        pair.error = !runs[0].ok ? runs[0].error : runs[1].error;
        if (!runs[0].ok && !runs[1].ok) pair.error = runs[0].error + "; " + runs[1].error;
        failed_[i] = true;
    } else if (runs[0].stat && runs[1].stat && *runs[0].stat > 0 && *runs[1].stat > 0) {
        log_ratios_[i].rounds.push_back(round);
        log_ratios_[i].log_ratios.push_back(std::log(*runs[1].stat / *runs[0].stat));
    }
    if (runs[0].ok && cells_[i].cell.device.empty()) cells_[i].cell.device = runs[0].device;
    std::vector<CompareTimingRow> timings;
    for (int s = 0; s < 2; ++s) timings.insert(timings.end(), runs[s].rows.begin(), runs[s].rows.end());
    tables_.commit(pair, timings);
    pair_s_[i] = seconds_since(t0);
    ++pairs_run_;
}

// After the rounds, outside every timed region and the budget: each cell's errors.csv
// rows, both sides (the readback with normals and the references cost more than the
// frames, so they must not sit between timed runs).
void Compare::error_pass() {
    if (instructions_) return; // the same rows as a time run, at valgrind's pace
    bool announced = false;
    for (size_t i = 0; i < cells_.size(); ++i) {
        if (tables_.errors_done(cells_[i].cell)) continue;
        if (!announced) std::fprintf(stderr, "compare: the error rows of both sides (not timed)\n");
        if (workers_.empty()) start_workers(-1);
        announced = true;
        std::vector<CsvRow> rows;
        for (int s = 0; s < 2; ++s) {
            SideRun r = run_side(i, s, 0, true);
            rows.insert(rows.end(), r.error_rows.begin(), r.error_rows.end());
        }
        check_stop(stop_);
        tables_.commit_errors(cells_[i].cell, rows);
    }
}

void Compare::seed(const std::vector<CsvRow> &pairs, const CsvRow &header) {
    CellKey key(header);
    size_t bi = 0, ci = 0, ei = 0, ri = 0;
    for (size_t k = 0; k < header.size(); ++k) {
        if (header[k] == "round") ri = k;
        if (header[k] == "baseline_stat") bi = k;
        if (header[k] == "candidate_stat") ci = k;
        if (header[k] == "error") ei = k;
    }
    std::map<std::string, size_t> index;
    for (size_t i = 0; i < cells_.size(); ++i) index[CellKey::of(cells_[i].cell)] = i;
    for (const CsvRow &r : pairs) {
        auto it = index.find(key(r));
        if (it == index.end()) continue;
        if (!r[ei].empty()) {
            failed_[it->second] = true;
            continue;
        }
        double b = std::atof(r[bi].c_str()), c = std::atof(r[ci].c_str());
        if (b > 0 && c > 0) {
            log_ratios_[it->second].rounds.push_back(std::atoi(r[ri].c_str()));
            log_ratios_[it->second].log_ratios.push_back(std::log(c / b));
        }
    }
}

std::vector<bool> Compare::open_cells() const {
    std::vector<std::string> group, backend;
    for (const PlannedCell &pc : cells_) {
        group.push_back(pc.cell.backend + "/" + pc.cell.interp);
        backend.push_back(pc.cell.backend);
    }
    std::vector<bool> open = undecided_cells(log_ratios_, group, backend, opt_.rule);
    for (size_t i = 0; i < open.size(); ++i) open[i] = open[i] && !failed_[i];
    return open;
}

void Compare::progress(int round, size_t i, int done_pairs, bool line) {
    double el = seconds_since(t0_);
    char head[160];
    std::snprintf(head, sizeof head, "compare round %d, cell %zu/%zu, %d pairs, elapsed %s", round + 1, i + 1,
                  cells_.size(), done_pairs, mmss(el).c_str());
    std::string s = head;
    if (opt_.budget_s > 0) s += " of budget " + mmss(opt_.budget_s);
    else {
        double left = double(cells_.size()) * opt_.rounds - double(done_pairs + tables_.finished_pairs().size());
        s += ", ETA " + (done_pairs ? mmss(el / done_pairs * std::max(left, 0.0)) : "?");
    }
    if (tty_) std::fprintf(stderr, "\r%s: %s\033[K", s.c_str(), cells_[i].cell.label().c_str());
    else if (line) std::fprintf(stderr, "%s\n", s.c_str());
    std::fflush(stderr);
}

int Compare::run() {
    if (cells_.empty()) throw RunError(2, "compare: the config has no cell to run (every scene skipped?)");
    if (opt_.resume) tables_.resume();
    else tables_.create();
    seed(tables_.finished_pairs(), tables_.pairs().header());
    std::string reason = "rounds";
    try {
        bool adaptive = opt_.budget_s > 0 && !instructions_;
        int min_rounds = std::min(opt_.rule.min_rounds, opt_.rounds);
        for (int round = 0; round < opt_.rounds; ++round) {
            std::vector<bool> open(cells_.size(), true);
            if (adaptive && round >= min_rounds && round % 2 == 0) {
                open = open_cells();
                if (std::none_of(open.begin(), open.end(), [](bool b) { return b; })) {
                    reason = "decided";
                    break;
                }
            }
            bool announced = false;
            for (size_t i = 0; i < cells_.size() && reason != "budget"; ++i) {
                if (!open[i] || failed_[i] || tables_.done(cells_[i].cell, round)) continue;
                if (opt_.budget_s > 0 && seconds_since(t0_) + pair_s_[i] > opt_.budget_s) {
                    reason = "budget";
                    break;
                }
                progress(round, i, pairs_run_, !announced);
                announced = true;
                run_pair(i, round);
            }
            if (reason == "budget") break;
        }
        error_pass();
    } catch (const Interrupted &) {
        if (tty_) std::fputc('\n', stderr);
        std::fprintf(stderr, "compare: interrupted; the tables hold every finished pair (continue with --resume)\n");
        workers_.clear();
        return 1;
    } catch (const RunError &) {
        if (tty_) std::fputc('\n', stderr);
        workers_.clear();
        throw;
    }
    workers_.clear();
    if (tty_) std::fputc('\n', stderr);
    int failed = int(std::count(failed_.begin(), failed_.end(), true));
    std::string restarts = opt_.restart_every > 0 ? "restarted every " + std::to_string(opt_.restart_every) + " rounds"
                                                  : "never restarted";
    std::fprintf(stderr,
                 "compare: %d pairs in %s (%s), %zu cells, %d failed, %d worker starts (%s); judge with "
                 "scripts/gate.py --ab %s\n",
                 pairs_run_, mmss(seconds_since(t0_)).c_str(),
                 reason == "decided"  ? "every check decided"
                 : reason == "budget" ? "budget spent"
                                      : "all rounds run",
                 cells_.size(), failed, worker_starts_, restarts.c_str(), opt_.out_dir.c_str());
    meta_["compare"]["ended_by"] = reason;
    meta_["compare"]["seconds"] = seconds_since(t0_);
    write_json_file(opt_.out_dir + "/meta.json", meta_);
    return 0;
}

} // namespace

int run_compare(const SweepConfig &config, const CompareOptions &options, nlohmann::json &meta,
                volatile std::sig_atomic_t *stop) {
    Compare c(config, options, meta, stop);
    return c.run();
}

} // namespace sb
