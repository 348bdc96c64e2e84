// Unit tests of the sweep: CSV writing and repair, config faults (exit 2 naming the file),
// resume refusals, failing and skipped scenes, and thread counts in child processes.
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

#include "sweep_csv.hpp"
#include "tables.hpp"

namespace {

const std::string kWork = SB_WORK_DIR;

std::string write_file(const std::string &name, const std::string &text) {
    std::system(("mkdir -p '" + kWork + "'").c_str());
    std::string p = kWork + "/" + name;
    std::ofstream(p) << text;
    return p;
}

std::string slurp(const std::string &p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// Runs `shadebench ARGS`, stderr to `err`; returns the exit code.
int shadebench(const std::string &args, std::string *err = nullptr) {
    // One log per process: ctest -j runs the tests of this file in parallel processes.
    std::string log = kWork + "/stderr." + std::to_string(getpid()) + ".txt";
    int st = std::system((std::string(SB_SHADEBENCH) + " " + args + " 2>'" + log + "' >/dev/null").c_str());
    if (err) *err = slurp(log);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::string fresh_dir(const std::string &name) {
    std::string d = kWork + "/" + name;
    std::system(("rm -rf '" + d + "'").c_str());
    return d;
}

const std::string kSeed = std::string(SB_SCENES_DIR) + "/seed-triangle.toml";

std::string config(const std::string &extra, const std::string &scenes = "") {
    return "backends = [\"soft\"]\ninterps = [\"gouraud\", \"ea\"]\nresolutions = [[32, 32]]\nframes = 2\nwarmup = 1\n" +
           extra + "\n[[scenes]]\nfile = \"" + kSeed + "\"\n" + scenes;
}

TEST(SweepCsv, QuotesFieldsWithCommasQuotesAndNewlines) {
    sb::CsvRow row{"plain", "llvmpipe (LLVM 15, 256 bits)", "say \"hi\"", "two\nlines", ""};
    std::string line = sb::csv_line(row);
    EXPECT_EQ(line, "plain,\"llvmpipe (LLVM 15, 256 bits)\",\"say \"\"hi\"\"\",two lines,\n");
    sb::CsvRow back;
    ASSERT_TRUE(sb::csv_parse_line(line.substr(0, line.size() - 1), back));
    row[3] = "two lines";
    EXPECT_EQ(back, row);
    EXPECT_FALSE(sb::csv_parse_line("a,\"open", back));
}

TEST(SweepCsv, RepairCutsOnlyATornLastLine) {
    std::string p = write_file("t.csv", "schema_version,a\n1,x\n1,y");
    sb::CsvTable t(p, {"schema_version", "a"});
    EXPECT_TRUE(t.repair());
    EXPECT_EQ(slurp(p), "schema_version,a\n1,x\n");
    EXPECT_FALSE(t.repair());
    t.append({{"1", "z"}});
    EXPECT_EQ(t.read().size(), 2u);
    EXPECT_EQ(t.remove_if([](const sb::CsvRow &r) { return r[1] == "x"; }), 1u);
    EXPECT_EQ(slurp(p), "schema_version,a\n1,z\n");
    sb::CsvTable other(p, {"schema_version", "b"});
    EXPECT_THROW(other.repair(), std::runtime_error); // another header: not ours to resume
}

TEST(SweepConfig, UnknownKeyExits2NamingTheFileAndKey) {
    std::string cfg = write_file("unknown.toml", config("colour = 3"));
    std::string err;
    EXPECT_EQ(shadebench("sweep --config " + cfg + " --out " + fresh_dir("o1"), &err), 2);
    EXPECT_NE(err.find("unknown.toml"), std::string::npos) << err;
    EXPECT_NE(err.find("unknown key 'colour'"), std::string::npos) << err;
}

TEST(SweepConfig, WrongTypeExits2) {
    std::string cfg = write_file("type.toml", "backends = \"soft\"\n" + config("").substr(config("").find('\n') + 1));
    std::string err;
    EXPECT_EQ(shadebench("sweep --config " + cfg + " --out " + fresh_dir("o2"), &err), 2);
    EXPECT_NE(err.find("type.toml: backends: expected an array, got a string"), std::string::npos) << err;
}

TEST(SweepConfig, BadValuesExit2) {
    std::string err;
    std::string cfg = write_file("interp.toml", config("").replace(config("").find("\"ea\""), 4, "\"eaa\""));
    EXPECT_EQ(shadebench("sweep --config " + cfg + " --out " + fresh_dir("o3"), &err), 2);
    EXPECT_NE(err.find("'eaa' is not one of"), std::string::npos) << err;
    cfg = write_file("levels.toml", config("") + "levels = [1, 2]\n");
    EXPECT_EQ(shadebench("sweep --config " + cfg + " --out " + fresh_dir("o3"), &err), 2);
    EXPECT_NE(err.find("has no generator mesh"), std::string::npos) << err;
    cfg = write_file("noscene.toml", config("", "[[scenes]]\nfile = \"missing.toml\"\n"));
    EXPECT_EQ(shadebench("sweep --config " + cfg + " --out " + fresh_dir("o3"), &err), 2);
    EXPECT_NE(err.find("missing.toml"), std::string::npos) << err;
}

TEST(SweepResume, RefusesAChangedConfigAndAnExistingRunWithoutResume) {
    std::string cfg = write_file("resume.toml", config(""));
    std::string out = fresh_dir("resume"), err;
    ASSERT_EQ(shadebench("sweep --config " + cfg + " --out " + out), 0);
    EXPECT_EQ(shadebench("sweep --config " + cfg + " --out " + out, &err), 2);
    EXPECT_NE(err.find("--resume"), std::string::npos) << err;
    EXPECT_EQ(shadebench("sweep --config " + cfg + " --out " + out + " --resume", &err), 0) << err;
    EXPECT_EQ(sbt::read_table(out + "/summary.csv").rows.size(), 2u); // nothing re-run
    write_file("resume.toml", config("").replace(config("").find("frames = 2"), 10, "frames = 3"));
    EXPECT_EQ(shadebench("sweep --config " + cfg + " --out " + out + " --resume", &err), 2);
    EXPECT_NE(err.find("changed"), std::string::npos) << err;
}

TEST(Sweep, AFailingSceneWritesErrorRowsAndTheSweepGoesOn) {
    std::string bad = write_file("bad-scene.toml",
                                 "name = \"bad\"\n[camera]\neye = [0, 0, 3]\ntarget = [0, 0, 0]\nfovy_deg = 45\n"
                                 "[light]\ndirection = [0, 0, 1]\n[[mesh]]\nfile = \"" +
                                     std::string(SB_SCENES_DIR) + "/../../tests/meshes/corpus/obj-nan.obj\"\n");
    std::string missing = write_file("missing-model.toml",
                                     "name = \"absent\"\n[camera]\neye = [0, 0, 3]\ntarget = [0, 0, 0]\nfovy_deg = 45\n"
                                     "[light]\ndirection = [0, 0, 1]\n[[mesh]]\nfile = \"not-fetched.obj\"\n");
    std::string cfg = write_file("fail.toml", config("", "[[scenes]]\nfile = \"" + bad + "\"\n[[scenes]]\nfile = \"" +
                                                             missing + "\"\n"));
    std::string out = fresh_dir("fail"), err;
    ASSERT_EQ(shadebench("sweep --config " + cfg + " --out " + out, &err), 0) << err;
    EXPECT_NE(err.find("skipping scene 'absent'"), std::string::npos) << err;
    sbt::Table s = sbt::read_table(out + "/summary.csv"), e = sbt::read_table(out + "/errors.csv");
    int good = 0, failed = 0;
    for (auto &r : s.rows) {
        EXPECT_NE(r.at("scene"), "absent");
        if (r.at("scene") == "bad") {
            ++failed;
            EXPECT_NE(r.at("error"), "");
            EXPECT_EQ(r.at("ms_median"), "");
        } else {
            ++good;
            EXPECT_EQ(r.at("error"), "");
        }
    }
    EXPECT_EQ(good, 2);
    EXPECT_EQ(failed, 2);
    for (auto &r : e.rows)
        if (r.at("scene") == "bad") {
            EXPECT_NE(r.at("error"), "");
        }
}

TEST(Sweep, EachLavapipeThreadCountRunsInItsOwnProcess) {
    std::string cfg = write_file("threads.toml", "backends = [\"soft\", \"lavapipe\"]\ninterps = [\"phong\"]\n"
                                                 "resolutions = [[32, 32]]\nframes = 2\nwarmup = 1\nthreads = [1, 2]\n"
                                                 "[[scenes]]\nfile = \"" + kSeed + "\"\n");
    std::string out = fresh_dir("threads"), err;
    ASSERT_EQ(shadebench("sweep --config " + cfg + " --out " + out, &err), 0) << err;
    std::set<std::string> cells;
    for (auto &r : sbt::read_table(out + "/summary.csv").rows) {
        EXPECT_EQ(r.at("error"), "") << r.at("backend");
        cells.insert(r.at("backend") + r.at("threads"));
    }
    EXPECT_EQ(cells, (std::set<std::string>{"soft1", "soft2", "lavapipe1", "lavapipe2"}));
    EXPECT_NE(err.find("child process"), std::string::npos) << err;
}

} // namespace

namespace {

// A kill after a cell's timings and errors were appended but before its summary row: the
// resumed run must drop the orphan rows and write the cell once.
TEST(SweepResume, AnUnfinishedCellIsRunAgainWithoutDuplicates) {
    std::string cfg = write_file("partial.toml", config(""));
    std::string out = fresh_dir("partial");
    ASSERT_EQ(shadebench("sweep --config " + cfg + " --out " + out), 0);
    sbt::Table before = sbt::read_table(out + "/summary.csv");
    ASSERT_EQ(before.rows.size(), 2u);
    std::string text = slurp(out + "/summary.csv");
    text.erase(text.rfind('\n', text.size() - 2) + 1); // drop the last cell's summary row
    std::ofstream(out + "/summary.csv", std::ios::trunc) << text;
    std::string err;
    ASSERT_EQ(shadebench("sweep --config " + cfg + " --out " + out + " --resume", &err), 0) << err;
    EXPECT_NE(err.find("[1/1]"), std::string::npos) << "exactly one cell re-run: " << err;
    sbt::Table s = sbt::read_table(out + "/summary.csv"), t = sbt::read_table(out + "/timings.csv"),
               e = sbt::read_table(out + "/errors.csv");
    EXPECT_EQ(s.rows.size(), 2u);
    EXPECT_EQ(t.rows.size(), 2u * 3u); // (warmup 1 + frames 2) per cell
    EXPECT_EQ(e.rows.size(), 2u * 2u); // each cell: ea-direct and phong-f64 (no exact: not analytic)
}

} // namespace
