"""Gate self-tests on real quick sweeps (issues 7 and 11): back-to-back reruns pass (no
false alarm) with the absolute check on, also when the host's speed moved between them
(stop 24's CI: three groups of both backends x1.54-x1.56); a sweep with SB_SIMD=scalar
(soft phong, ea, taylor and quadratic x1.86-x2.64 over the host's shift) fails it, which
the old per-cell check could never do; soft ea timed as ea-direct shows in the ratios,
printed as information; a 20% larger RMSE fails the accuracy check. The sweeps run here, once per session, with the built shadebench
(SB_SHADEBENCH, default build/shadebench); scripts/test.sh then gates the first run
against results/baseline."""
from __future__ import annotations

import csv
import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from conftest import ROOT, cell_mask, read_csv, run_script, write_csv

SHADEBENCH = Path(os.environ.get("SB_SHADEBENCH", ROOT / "build" / "shadebench"))
RUNS = Path(os.environ.get("SB_QUICK_RUNS_DIR", ROOT / "build" / "quick-runs"))
QUICK = ROOT / "bench" / "sweeps" / "quick.toml"
KEY = ["backend", "device", "scene", "mesh_level", "width", "height", "threads"]


def sweep(out: Path, **env: str) -> Path:
    subprocess.run([str(SHADEBENCH), "sweep", "--config", str(QUICK), "--out", str(out)],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   timeout=600, env=dict(os.environ, **env))
    return out


@pytest.fixture(scope="session")
def quick_runs() -> list[Path]:
    """Four back-to-back quick sweeps: run0 is the baseline of the others."""
    assert SHADEBENCH.is_file(), f"{SHADEBENCH}: build shadebench first (scripts/setup.sh)"
    shutil.rmtree(RUNS, ignore_errors=True)
    return [sweep(RUNS / f"run{i}") for i in range(4)]


@pytest.fixture(scope="session")
def scalar_run(quick_runs) -> Path:
    """The quick sweep with the soft path's scalar kernels (SB_SIMD=scalar)."""
    return sweep(RUNS / "scalar", SB_SIMD="scalar")


def gate(base: Path, cur: Path) -> subprocess.CompletedProcess:
    # Same machine, back to back: the absolute checks are on too.
    return run_script("gate.py", "--baseline", base, "--current", cur)


def fails(r: subprocess.CompletedProcess) -> list[str]:
    return [l for l in r.stdout.splitlines() if l.rstrip().endswith("FAIL")]


@pytest.mark.parametrize("i", [1, 2, 3])
def test_back_to_back_reruns_pass(quick_runs, i):
    r = gate(quick_runs[0], quick_runs[i])
    assert r.returncode == 0, "\n".join(fails(r)) + r.stderr
    for name in ("accuracy rmse", "ratio soft ea/phong", "ratio lavapipe ea/gouraud"):
        assert name in r.stdout
    # Images are deterministic: the error tables are identical between reruns.
    assert (quick_runs[0] / "errors.csv").read_bytes() == (quick_runs[i] / "errors.csv").read_bytes()


def test_scalar_kernels_fail_the_absolute_check(quick_runs, scalar_run):
    """Issue 11: with SB_SIMD=scalar soft cells are up to x2.9 slower, and the old absolute
    check passed it (its smallest Holm-corrected p was 0.0128 > alpha). Per group, over its
    cells (26 in the quick sweep), the exact Wilcoxon test fires: soft groups fail, over the
    host's shift (lavapipe's, untouched), and lavapipe's do not: a lavapipe group is never
    far over the shift its own backend sets (stop 24's CI: lavapipe/gouraud x1.508 on a
    slower host failed the absolute limit alone)."""
    meta = json.loads((scalar_run / "meta.json").read_text())
    assert meta["soft_simd"] == "scalar"
    r = gate(quick_runs[0], scalar_run)
    assert r.returncode == 1, r.stdout[-3000:]
    f = fails(r)
    assert f and all(l.startswith("absolute time") and " soft/" in l for l in f), f
    assert any(" soft/phong " in l or " soft/ea " in l for l in f), f
    # Every cell of the group counts (the quick sweep's count: 20 before issue 12's levels, 24 after).
    interp = re.search(r" soft/(\S+) ", f[0]).group(1)
    with (scalar_run / "timings.csv").open() as t:
        cells = {(x["scene"], x["mesh_level"], x["width"], x["height"], x["threads"])
                 for x in csv.DictReader(t) if x["backend"] == "soft" and x["interp"] == interp}
    assert len(cells) >= 6 and f"over {len(cells)} cells" in f[0], (len(cells), f)


def test_soft_ea_timed_as_ea_direct_shows_in_the_ratios(quick_runs, tmp_path):
    cur = tmp_path / "slow"
    shutil.copytree(quick_runs[1], cur)
    for name, cols in (("summary.csv", ["ms_median", "ms_min", "ms_p90", "mpix_per_s", "mtri_per_s"]),
                       ("timings.csv", ["ms"])):
        df = read_csv(cur / name)
        key = KEY + (["frame"] if name == "timings.csv" else [])
        direct = df[cell_mask(df, backend="soft", interp="ea-direct")].set_index(key)[cols]
        assert len(direct) > 0, "the quick sweep must time soft ea-direct"
        for i in df.index[cell_mask(df, backend="soft", interp="ea")]:
            df.loc[i, cols] = direct.loc[tuple(df.loc[i, key])].to_numpy()
        write_csv(df, cur / name)
    r = run_script("gate.py", "--baseline", quick_runs[0], "--current", cur, "--no-absolute")
    assert r.returncode == 0, r.stdout[-2000:]  # information: gate --ab judges time
    geo = next(l for l in r.stdout.splitlines()
               if l.startswith("ratio soft ea/phong") and "geomean" in l)
    x = float(re.search(r"x([0-9.]+) of baseline", geo).group(1))
    assert x > 1.5 and geo.rstrip().endswith("info"), geo


def test_twenty_percent_larger_rmse_in_one_cell_fails_the_accuracy_check(quick_runs, tmp_path):
    cur = tmp_path / "worse"
    shutil.copytree(quick_runs[1], cur)
    df = read_csv(cur / "errors.csv")
    target = df.index[cell_mask(df, backend="lavapipe", interp="phong", scene="sphere-specular",
                                reference="exact")][0]
    df.loc[target, "rmse"] = f"{float(df.loc[target, 'rmse']) * 1.2:.9g}"
    write_csv(df, cur / "errors.csv")
    r = run_script("gate.py", "--baseline", quick_runs[0], "--current", cur, "--no-absolute")
    assert r.returncode == 1
    f = fails(r)
    assert len(f) == 1 and f[0].startswith("accuracy rmse") and "sphere-specular" in f[0], f


def test_missing_and_malformed_tables_exit_2(quick_runs, tmp_path):
    broken = tmp_path / "broken"
    shutil.copytree(quick_runs[1], broken)
    (broken / "summary.csv").unlink()
    r = run_script("gate.py", "--baseline", quick_runs[0], "--current", broken)
    assert r.returncode == 2 and "summary.csv" in r.stderr and r.stderr.count("\n") == 1, r.stderr
    shutil.copy(quick_runs[1] / "summary.csv", broken / "summary.csv")
    (broken / "errors.csv").write_text("schema_version,backend\n1,soft,extra,fields\n")
    r = run_script("gate.py", "--baseline", quick_runs[0], "--current", broken)
    assert r.returncode == 2 and "errors.csv" in r.stderr, r.stderr
