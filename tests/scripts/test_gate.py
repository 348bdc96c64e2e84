"""Self-tests of scripts/gate.py on edited copies of the fixture run (issue 7), run
in-process (conftest.run_main) so that mutmut can attribute them (issue 18)."""
from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from conftest import SCRIPTS, cell_mask, edit_csv, read_csv, run_main, write_csv

sys.path.insert(0, str(SCRIPTS))
import gate  # noqa: E402

SOFT_EA = dict(backend="soft", interp="ea")
MEASURES = ["ms_median", "ms_min", "ms_p90"]


def gate_run(base: Path, cur: Path, *extra: str):
    return run_main("gate", "--baseline", base, "--current", cur, *extra)


def fail_rows(stdout: str) -> list[str]:
    return [line for line in stdout.splitlines() if line.rstrip().endswith("FAIL")]


def scale_times(run: Path, factor_of) -> None:
    """Multiply each cell's times in summary.csv and timings.csv by factor_of(row)."""
    def scale(cols):
        def change(df: pd.DataFrame) -> pd.DataFrame:
            for i, row in df.iterrows():
                for c in cols:
                    if df.at[i, c] != "":
                        df.at[i, c] = f"{float(df.at[i, c]) * factor_of(row):.6g}"
            return df
        return change
    edit_csv(run / "summary.csv", scale(MEASURES))
    edit_csv(run / "timings.csv", scale(["ms", "gpu_ms"]))


def test_identical_runs_pass(run_copy):
    a, b = run_copy("a"), run_copy("b")
    r = gate_run(a, b)
    assert r.returncode == 0, r.stdout + r.stderr
    assert fail_rows(r.stdout) == []
    assert r.stdout.strip().splitlines()[-1].endswith("-> PASS")
    # Every kind of check ran: the table has rows of each.
    for name in ("accuracy rmse", "ratio soft ea/phong", "ratio lavapipe ea/gouraud",
                 "absolute time"):
        assert name in r.stdout


def test_rerun_noise_passes(run_copy):
    """Per-cell timing noise of +-5% (a rerun) moves no ratio past its tolerance."""
    a, b = run_copy("a"), run_copy("b")
    rng = np.random.default_rng(7)
    factors: dict[tuple, float] = {}

    def noise(row: pd.Series) -> float:
        key = tuple(row[c] for c in gate.CELL_COLS)
        return factors.setdefault(key, float(rng.uniform(0.95, 1.05)))
    scale_times(b, noise)
    r = gate_run(a, b)
    assert r.returncode == 0, r.stdout


def test_larger_rmse_in_one_cell_fails_accuracy(run_copy):
    a, b = run_copy("a"), run_copy("b")
    cell = dict(backend="soft", interp="phong", scene="sphere", mesh_level="2", width="64",
                reference="exact")
    edit_csv(b / "errors.csv", lambda df: df.assign(rmse=np.where(
        cell_mask(df, **cell), (df["rmse"].replace("", "nan").astype(float) * 1.2)
        .map(lambda x: f"{x:.6g}"), df["rmse"])))
    r = gate_run(a, b)
    assert r.returncode == 1
    fails = fail_rows(r.stdout)
    assert len(fails) == 1, fails
    assert fails[0].startswith("accuracy rmse")
    assert "soft/phong/sphere/L2/64x64/t2/ref=exact" in fails[0]
    assert "0.00132" in fails[0]  # 0.0011 * 1.2


def test_change_under_the_absolute_floor_passes(run_copy):
    """soft phong vs phong-f64 has rmse 1e-7: +50% is last-bit noise, under the 2e-6 floor."""
    a, b = run_copy("a"), run_copy("b")
    cell = dict(backend="soft", interp="phong", scene="sphere", reference="phong-f64")
    edit_csv(b / "errors.csv", lambda df: df.assign(rmse=np.where(
        cell_mask(df, **cell), "1.5e-07", df["rmse"])))
    r = gate_run(a, b)
    assert r.returncode == 0, fail_rows(r.stdout)


def time_ea_as_ea_direct(run: Path) -> None:
    """Soft ea cells timed like ea-direct (the slower per-pixel slerp)."""
    for name, cols in (("summary.csv", MEASURES), ("timings.csv", ["ms"])):
        df = read_csv(run / name)
        key = [c for c in gate.CELL_COLS if c != "interp"]
        key += ["frame"] if name == "timings.csv" else []
        direct = df[cell_mask(df, backend="soft", interp="ea-direct")].set_index(key)[cols]
        ea = cell_mask(df, **SOFT_EA)
        for i in df.index[ea]:
            k = tuple(df.loc[i, key])
            df.loc[i, cols] = direct.loc[k].to_numpy()
        write_csv(df, run / name)


def test_ratios_are_information_in_the_committed_mode(run_copy):
    """Across machines a ratio's geometric mean moved x1.47 on a clean run (issue 11), so
    gate.toml prints the ratios without judging them: soft ea timed as ea-direct shows its
    x2+ ratio, and the gate passes (gate --ab is what judges time)."""
    a, b = run_copy("a"), run_copy("b")
    time_ea_as_ea_direct(b)
    r = gate_run(a, b, "--no-absolute")
    assert r.returncode == 0, fail_rows(r.stdout)
    geo = [l for l in r.stdout.splitlines() if l.startswith("ratio soft ea/phong") and "geomean" in l]
    assert len(geo) == 1 and "information" in geo[0] and geo[0].rstrip().endswith("info"), geo
    # The groups are printed unjudged: soft sphere L1 64x64 ea/phong was 3.0/2.5 = 1.2,
    # now 8.0/2.5 = 3.2.
    assert any("soft/ea:phong/sphere/L1/64x64/t2" in line and "3.200 (baseline 1.200" in line
               and line.rstrip().endswith("info") for line in r.stdout.splitlines())


def test_a_ratio_with_max_increase_is_judged(run_copy, tmp_path):
    a, b = run_copy("a"), run_copy("b")
    time_ea_as_ea_direct(b)
    cfg = tmp_path / "gate.toml"
    text = (gate.DEFAULT_CONFIG).read_text()
    cfg.write_text(text.replace('num = "ea"\nden = "phong"\n', 'num = "ea"\nden = "phong"\n'
                                'max_increase = 0.5\n', 1))
    r = gate_run(a, b, "--no-absolute", "--config", cfg)
    assert r.returncode == 1
    fails = fail_rows(r.stdout)
    # One verdict, the geometric mean over the fixture's 8 groups (sphere 3 levels +
    # seed-triangle, at 2 resolutions).
    assert len(fails) == 1 and fails[0].startswith("ratio soft ea/phong"), fails
    assert "geomean over 8 groups" in fails[0]


def test_the_judged_groups_are_chosen_on_the_baseline(run_copy):
    """Issue 11: multiplying every time of a run by 1.3 moved which groups crossed the
    0.2 ms floor, and turned PASS into REGRESSION. The floor now looks at the baseline
    only, so a uniformly faster or slower machine averages the same groups."""
    a, b, c = run_copy("a"), run_copy("b"), run_copy("c")
    scale_times(b, lambda row: 0.05)  # every group's den now under 0.2 ms in b

    def geomeans(run: Path) -> list[str]:
        out = gate_run(a, run, "--no-absolute").stdout.splitlines()
        return [re.search(r"geomean over \d+ groups", l).group(0) for l in out if "geomean over" in l]
    assert geomeans(b) == geomeans(c) and len(geomeans(b)) == 4, (geomeans(b), geomeans(c))
    r = gate_run(a, b, "--no-absolute")
    geo = [l for l in r.stdout.splitlines() if "geomean over" in l]
    assert all("x1.000 of baseline" in l for l in geo), geo


def test_missing_cell_fails_and_new_cell_is_a_note(run_copy):
    a, b = run_copy("a"), run_copy("b")
    gone = dict(backend="lavapipe", interp="phong", scene="sphere", mesh_level="3",
                width="128")
    for name in ("summary.csv", "errors.csv", "timings.csv"):
        edit_csv(b / name, lambda df: df[~cell_mask(df, **gone)])
    r = gate_run(a, b)
    assert r.returncode == 1
    fails = fail_rows(r.stdout)
    assert any(f.startswith("missing cell") and "lavapipe/phong/sphere/L3/128x128" in f
               for f in fails)
    assert any(f.startswith("missing error row") for f in fails)
    # The other way round the same cell is new: reported, not judged.
    r = gate_run(b, a)
    assert "new cell" in r.stdout
    assert r.returncode == 0, fail_rows(r.stdout)


def test_newly_failed_cell_fails(run_copy):
    a, b = run_copy("a"), run_copy("b")
    cell = dict(backend="soft", interp="gouraud", scene="sphere", mesh_level="1", width="64")

    def failed(df: pd.DataFrame) -> pd.DataFrame:
        m = cell_mask(df, **cell)
        for c in gate.NUMERIC_COLS["summary.csv"][2:]:
            df.loc[m, c] = ""
        df.loc[m, "error"] = "render: out of memory"
        return df
    edit_csv(b / "summary.csv", failed)
    r = gate_run(a, b, "--no-absolute")
    assert r.returncode == 1
    assert any(f.startswith("failed cell") and "out of memory" in f for f in fail_rows(r.stdout))


def loose_alpha(tmp_path: Path) -> Path:
    """gate.toml with absolute.alpha 0.05: the fixture has 8 cells per group, so the exact
    Wilcoxon test's smallest p is 2^-8 = 0.0039, 0.027 after Holm over its 7 groups (the
    quick sweep's 20 cells reach 1e-6: test_gate_real.py fires it at alpha 0.01)."""
    cfg = tmp_path / "gate-loose.toml"
    cfg.write_text(gate.DEFAULT_CONFIG.read_text().replace("alpha = 0.01\ncorrection", "alpha = 0.05\ncorrection"))
    assert "alpha = 0.05" in cfg.read_text()
    return cfg


def test_absolute_slowdown_fails_on_the_same_machine(run_copy, tmp_path):
    """soft x2, lavapipe unchanged: x2 over the host's shift (lavapipe's), beyond x1.8."""
    a, b = run_copy("a"), run_copy("b")
    scale_times(b, lambda row: 2.0 if row["backend"] == "soft" else 1.0)
    cfg = loose_alpha(tmp_path)
    r = gate_run(a, b, "--config", cfg)
    assert r.returncode == 1
    fails = fail_rows(r.stdout)
    assert sorted(f.split()[2] for f in fails) == ["soft/ea", "soft/ea-direct", "soft/gouraud",
                                                  "soft/phong"], fails
    assert all(f.startswith("absolute time") and "over 8 cells" in f for f in fails), fails
    # Forced off, or another machine: skipped, and the rest passes.
    r = gate_run(a, b, "--no-absolute", "--config", cfg)
    assert r.returncode == 0 and "--no-absolute" in r.stdout
    meta = json.loads((b / "meta.json").read_text())
    (b / "meta.json").write_text(json.dumps(meta | {"host": "other-host"}))
    r = gate_run(a, b, "--config", cfg)
    assert r.returncode == 0
    assert "different machine" in r.stdout


def test_absolute_slowdowns_inside_the_far_limit_pass(run_copy, tmp_path):
    """x1.3 everywhere is significant, but within the x1.5 that whole-run noise on a shared
    machine reaches: not judged here; gate --ab finds it. x1.6 everywhere is beyond x1.5,
    but a host that got slower (stop 24's CI: one build, x1.54-x1.56 back to back) moves
    every group alike, so over the host's shift nothing moved; and soft x1.6 beside an
    unchanged lavapipe is inside the x1.8 over the host (whole runs of one build reached x1.74)."""
    cfg = loose_alpha(tmp_path)
    for factor, soft, host in ((1.3, 1.3, "1.300"), (1.6, 1.6, "1.600"), (1.0, 1.6, "1.000")):
        a, b = run_copy(f"a{soft}{factor}"), run_copy(f"b{soft}{factor}")
        scale_times(b, lambda row: soft if row["backend"] == "soft" else factor)
        r = gate_run(a, b, "--config", cfg)
        assert r.returncode == 0, fail_rows(r.stdout)
        rows = [l for l in r.stdout.splitlines() if l.startswith("absolute time")]
        assert len(rows) == 8 and f"x{host} (" in rows[0] and rows[0].rstrip().endswith("info"), rows
        assert all(f"x{soft:.3f} over" in l for l in rows if " soft/" in l), rows
        assert all(l.rstrip().endswith("pass") for l in rows[1:]), rows


def test_holm_and_bh_adjustments():
    assert gate.adjust_pvalues([0.01, 0.04, 0.03], "holm") == pytest.approx([0.03, 0.06, 0.06])
    assert gate.adjust_pvalues([0.01, 0.04, 0.03], "bh") == pytest.approx([0.03, 0.04, 0.04])


def break_row_fields(path: Path) -> None:
    lines = path.read_text().splitlines()
    lines[3] += ",extra,fields"
    path.write_text("\n".join(lines) + "\n")


BAD_INPUTS = {
    "missing csv": (lambda d: (d / "errors.csv").unlink(), "errors.csv: missing"),
    "malformed csv": (lambda d: break_row_fields(d / "summary.csv"),
                      "summary.csv: malformed CSV"),
    "empty csv": (lambda d: (d / "timings.csv").write_text(""), "timings.csv: malformed CSV"),
    "missing column": (lambda d: edit_csv(d / "errors.csv", lambda df: df.drop(columns="rmse")),
                       "errors.csv: missing columns: rmse"),
    "not a number": (lambda d: edit_csv(d / "summary.csv", lambda df: df.assign(
        ms_median=df["ms_median"].where(df.index != 0, "fast"))),
        "summary.csv: line 2: ms_median 'fast' is not a number"),
    "schema version": (lambda d: edit_csv(d / "errors.csv", lambda df: df.assign(
        schema_version="2")), "errors.csv: line 2: schema_version '2'"),
    "no schema column": (lambda d: edit_csv(d / "summary.csv", lambda df: df.drop(
        columns="schema_version")), "summary.csv: first column must be schema_version"),
    "duplicate cell": (lambda d: edit_csv(d / "summary.csv", lambda df: pd.concat(
        [df, df.iloc[[0]]])), "summary.csv: line"),
    "meta json": (lambda d: (d / "meta.json").write_text("{not json"), "meta.json: malformed"),
}


@pytest.mark.parametrize("fault", sorted(BAD_INPUTS))
def test_bad_input_exits_2_with_one_clear_line(run_copy, fault):
    a, b = run_copy("a"), run_copy("b")
    damage, message = BAD_INPUTS[fault]
    damage(b)
    r = gate_run(a, b)
    assert r.returncode == 2, r.stdout + r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("gate: bad input: "), r.stderr
    assert str(b) in lines[0] and message in lines[0], lines[0]


def test_missing_directory_exits_2(run_copy, tmp_path):
    r = gate_run(run_copy("a"), tmp_path / "nope")
    assert r.returncode == 2
    assert "nope: not a directory" in r.stderr


def test_bad_config_exits_2(run_copy, tmp_path):
    cfg = tmp_path / "gate.toml"
    cfg.write_text("[accuracy]\nrmse = { rel = 0.05 }\n")
    r = gate_run(run_copy("a"), run_copy("b"), "--config", cfg)
    assert r.returncode == 2
    assert "accuracy.rmse needs exactly rel and abs" in r.stderr
