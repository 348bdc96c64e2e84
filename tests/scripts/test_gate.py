"""Self-tests of scripts/gate.py on edited copies of the fixture run (issue 7)."""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from conftest import SCRIPTS, cell_mask, edit_csv, read_csv, run_script, write_csv

sys.path.insert(0, str(SCRIPTS))
import gate  # noqa: E402

SOFT_EA = dict(backend="soft", interp="ea")
MEASURES = ["ms_median", "ms_min", "ms_p90"]


def gate_run(base: Path, cur: Path, *extra: str):
    return run_script("gate.py", "--baseline", base, "--current", cur, *extra)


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


def test_soft_ea_replaced_by_ea_direct_fails_ratio(run_copy):
    """Soft ea cells timed like ea-direct (the slower per-pixel slerp) trip the ratio check."""
    a, b = run_copy("a"), run_copy("b")
    for name, cols in (("summary.csv", MEASURES), ("timings.csv", ["ms"])):
        df = read_csv(b / name)
        key = [c for c in gate.CELL_COLS if c != "interp"]
        key += ["frame"] if name == "timings.csv" else []
        direct = df[cell_mask(df, backend="soft", interp="ea-direct")].set_index(key)[cols]
        ea = cell_mask(df, **SOFT_EA)
        for i in df.index[ea]:
            k = tuple(df.loc[i, key])
            df.loc[i, cols] = direct.loc[k].to_numpy()
        write_csv(df, b / name)
    r = gate_run(a, b, "--no-absolute")
    assert r.returncode == 1
    fails = fail_rows(r.stdout)
    assert fails and all(f.startswith(("ratio soft ea/phong", "ratio soft ea/gouraud"))
                         for f in fails), fails
    # One verdict per ratio (the geometric mean over the fixture's 8 groups: sphere 3
    # levels + seed-triangle, at 2 resolutions), both failing.
    assert len(fails) == 2, fails
    assert any(f.startswith("ratio soft ea/phong") and "geomean over 8 groups" in f for f in fails)
    # The groups are printed unjudged: soft sphere L1 64x64 ea/phong was 3.0/2.5 = 1.2,
    # now 8.0/2.5 = 3.2.
    assert any("soft/ea:phong/sphere/L1/64x64/t2" in line and "3.200 (baseline 1.200" in line
               and line.rstrip().endswith("info") for line in r.stdout.splitlines())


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


def with_frames(run: Path, n: int, slowdown: float) -> None:
    """Rewrite timings.csv with n timed frames per cell around slowdown x its median."""
    s = read_csv(run / "summary.csv")
    s = s[s["error"] == ""]
    jitter = np.linspace(-0.03, 0.03, n)
    rows = []
    for _, r in s.iterrows():
        for f, j in enumerate(jitter):
            ms = float(r["ms_median"]) * slowdown * (1 + j)
            rows.append({**{c: r[c] for c in ["schema_version"] + gate.CELL_COLS},
                         "triangles": r["triangles"], "frame": str(f), "warmup": "0",
                         "ms": f"{ms:.6g}", "gpu_ms": "", "error": ""})
    write_csv(pd.DataFrame(rows), run / "timings.csv")


def test_absolute_slowdown_fails_on_the_same_machine(run_copy):
    a, b = run_copy("a"), run_copy("b")
    with_frames(a, 20, 1.0)
    with_frames(b, 20, 1.5)
    r = gate_run(a, b)
    assert r.returncode == 1
    fails = fail_rows(r.stdout)
    assert fails and all(f.startswith("absolute time") for f in fails)
    # Forced off, or another machine: skipped, and the ratios alone pass.
    r = gate_run(a, b, "--no-absolute")
    assert r.returncode == 0 and "--no-absolute" in r.stdout
    meta = json.loads((b / "meta.json").read_text())
    (b / "meta.json").write_text(json.dumps(meta | {"host": "other-host"}))
    r = gate_run(a, b)
    assert r.returncode == 0
    assert "different machine" in r.stdout


def test_absolute_small_slowdown_passes(run_copy):
    a, b = run_copy("a"), run_copy("b")
    with_frames(a, 20, 1.0)
    with_frames(b, 20, 1.05)  # significant, but under max_slowdown
    assert gate_run(a, b).returncode == 0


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
