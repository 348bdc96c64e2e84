"""`shadebench compare` on real builds (issue 11): the tables it writes (sides, rounds,
ABBA order, resume, worker restarts) and its failures (bad values, exit 2; missing,
crashing or old baselines, run failures). The builds and helpers are in compare_common.py.
"""
from __future__ import annotations

import csv
import json
import signal
import subprocess
import time

import pytest

from compare_common import (ENV, SHADEBENCH, VARIANT, compare, gate_ab, need, rows, verdicts,
                            write_config)
from compare_common import soft_config  # noqa: F401 (a fixture)


# --------------------------------------------------------------------------- the tables

def test_cells_the_pinned_baseline_does_not_know_are_not_compared(tmp_path):
    """After main gains an interpolant (taylor, quadratic), the gate config may list it while
    the pinned build predates it. Simulated with a real worker whose requests for ea-direct
    are renamed on the way in to a name no build knows, so it answers as an old build does
    ("unknown interpolant"). Its cells are "not compared", named, outside the exit code:
    neither a crash nor a regression, and the known cells are still judged."""
    old = tmp_path / "old-build.sh"
    old.write_text("#!/bin/sh\n"
                   f'[ "$1" = compare-worker ] || exec "{SHADEBENCH}" "$@"\n'
                   "sed -u 's/\"interp\":\"ea-direct\"/\"interp\":\"zz-newer-than-pin\"/' "
                   f'| "{SHADEBENCH}" "$@"\n')
    old.chmod(0o755)
    cfg = write_config(tmp_path / "c.toml", interps=("gouraud", "ea-direct"),
                       scenes=(("sphere", [2]), ("torus", [3])))
    out = tmp_path / "new"
    r = compare(out, cfg, old, None, "--rounds", "8")
    assert r.returncode == 0, r.stderr
    g = gate_ab(out)
    assert g.returncode in (0, 3), g.stdout + g.stderr
    new = {r[1]: r for r in rows(g.stdout) if r[0] == "new cell"}
    assert sorted(new) == ["soft/ea-direct/sphere/L2/256x256/t1", "soft/ea-direct/torus/L3/256x256/t1"]
    assert all(r[-1] == "not compared" and "zz-newer-than-pin" in r[3] for r in new.values())
    errs = [r for r in rows(g.stdout) if r[0] == "new error row"]
    assert errs and all(r[-1] == "not compared" and "ea-direct" in r[1] for r in errs)
    assert f"{len(new) + len(errs)} not compared" in g.stdout.splitlines()[-1]
    assert "move the pin" in g.stdout
    assert "soft/gouraud" in verdicts(g.stdout, "time interp")
    assert "soft/ea-direct" not in verdicts(g.stdout, "time interp")
    assert not [r for r in rows(g.stdout) if r[-1] == "FAIL"], g.stdout


@pytest.mark.parametrize("flag, starts", [((), 2), (("--restart-every", "1"), 4),
                                         (("--restart-every", "0"), 1)])
def test_workers_are_restarted_every_block_of_rounds(tmp_path, flag, starts):
    """A worker process carries an offset of its own (lavapipe: x0.954-x1.021 between
    identical-build runs, GATE.md), which rounds served by one process cannot see. So each
    side's workers start afresh every --restart-every rounds (default 2). The baseline here
    is a real worker behind a wrapper that logs, per process it starts, every request the
    worker gets: 4 rounds of 2 cells must reach 4 / restart_every processes, each with its
    block's timed requests (2 rounds x 2 cells), the last one also the error pass's."""
    log = tmp_path / "requests"
    wrap = tmp_path / "logging-build.sh"
    wrap.write_text("#!/bin/sh\n"
                    f'[ "$1" = compare-worker ] || exec "{SHADEBENCH}" "$@"\n'
                    f'tee "{log}.$$" | "{SHADEBENCH}" "$@"\n')
    wrap.chmod(0o755)
    cfg = write_config(tmp_path / "c.toml", interps=("gouraud", "phong"), scenes=(("sphere", [2]),))
    out = tmp_path / "ab"
    r = compare(out, cfg, wrap, None, "--rounds", "4", *flag)
    assert r.returncode == 0, r.stderr
    logs = sorted(tmp_path.glob("requests.*"), key=lambda p: p.stat().st_mtime)
    lines = [p.read_text().splitlines() for p in logs]
    timed = [sum('"errors":false' in l and '"warm":true' not in l for l in ls) for ls in lines]
    every = 4 // starts
    assert timed == [2 * every] * starts, timed
    # Each side warms its short cells up before timing them (compare_run.cpp, kWarmMs):
    # every timed request of these sub-millisecond cells has a warm-up request before it.
    for ls in lines:
        for k, l in enumerate(ls):
            if '"errors":false' in l and '"warm":true' not in l:
                assert k > 0 and '"warm":true' in ls[k - 1], ls[max(0, k - 2):k + 1]
    assert sum('"errors":true' in l for l in logs[-1].read_text().splitlines()) == 2
    meta = json.loads((out / "meta.json").read_text())
    assert meta["compare"]["restart_every"] == (every if starts > 1 else 0)
    by_side = {side: [w for w in meta["compare"]["worker_starts"] if w["side"] == side]
               for side in ("baseline", "candidate")}
    for side, ws in by_side.items():
        assert [w["round"] for w in ws] == list(range(0, 4, every)), (side, ws)
        assert len({w["pid"] for w in ws}) == starts, (side, ws)
    assert f"{2 * starts} worker starts" in r.stderr.splitlines()[-1], r.stderr
    with (out / "pairs.csv").open() as f:
        assert len(list(csv.DictReader(f))) == 8


def test_tables_have_side_and_round_and_abba_order(tmp_path, soft_config):
    out = tmp_path / "fixed"
    r = compare(out, soft_config, SHADEBENCH, need(VARIANT), "--rounds", "12")
    assert r.returncode == 0, r.stderr
    with (out / "timings.csv").open() as f:
        t = list(csv.DictReader(f))
    header = list(t[0])
    assert header[:11] == ["schema_version", "backend", "device", "interp", "scene", "mesh_level",
                           "width", "height", "threads", "side", "round"]
    assert {r["side"] for r in t} == {"baseline", "candidate"}
    assert {int(r["round"]) for r in t} == set(range(12))
    with (out / "pairs.csv").open() as f:
        pairs = list(csv.DictReader(f))
    assert len(pairs) == 9 * 12
    # Cell i in round r runs the baseline first when r + i is even: AB BA AB ... per round.
    firsts = [p["first"] for p in pairs if p["round"] == "0"]
    assert firsts == ["baseline", "candidate"] * 4 + ["baseline"]
    cell0 = [p["first"] for p in pairs if p["interp"] == "gouraud" and p["mesh_level"] == "2"]
    assert cell0 == ["baseline", "candidate"] * 6
    with (out / "errors.csv").open() as f:
        e = list(csv.DictReader(f))
    assert {r["side"] for r in e} == {"baseline", "candidate"}


def test_resume_after_sigkill_keeps_every_finished_pair(tmp_path, soft_config):
    out = tmp_path / "killed"
    cmd = [str(SHADEBENCH), "compare", "--config", str(soft_config), "--out", str(out),
           "--baseline", str(SHADEBENCH), "--rounds", "40"]
    p = subprocess.Popen(cmd, env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    pairs = out / "pairs.csv"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if pairs.exists() and pairs.read_text().count("\n") > 30:
            break
        time.sleep(0.05)
    p.send_signal(signal.SIGKILL)
    p.wait()
    before = pairs.read_text().splitlines()[1:]
    assert len(before) >= 30
    # A torn last line, as a kill in the middle of a write would leave.
    with (out / "timings.csv").open("a") as f:
        f.write("1,soft,cpu,phong,sph")
    r = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, env=ENV, timeout=600)
    assert r.returncode == 0, r.stderr
    assert "torn last line" in r.stderr
    after = pairs.read_text().splitlines()[1:]
    assert set(before) <= set(after) and len(after) == len(set(after)) == 9 * 40
    with (out / "timings.csv").open() as f:
        keys = [(r["interp"], r["scene"], r["mesh_level"], r["side"], r["round"], r["frame"])
                for r in csv.DictReader(f)]
    assert len(keys) == len(set(keys)) == 9 * 40 * 2 * 6
    assert gate_ab(out).returncode in (0, 3)


def test_resume_is_refused_with_another_build_or_environment(tmp_path, soft_config):
    out = tmp_path / "done"
    assert compare(out, soft_config, SHADEBENCH, None, "--rounds", "1").returncode == 0
    r = compare(out, soft_config, SHADEBENCH, None, "--rounds", "2")
    assert r.returncode == 2 and "--resume" in r.stderr
    r = compare(out, soft_config, need(VARIANT), None, "--rounds", "2", "--resume")
    assert r.returncode == 2 and "baseline executable" in r.stderr, r.stderr
    r = compare(out, soft_config, SHADEBENCH, None, "--rounds", "2", "--resume",
                "--baseline-env", "SB_SIMD=scalar")
    assert r.returncode == 2 and "environment" in r.stderr, r.stderr


# --------------------------------------------------------------------------- failures

def test_bad_values_exit_2(tmp_path, soft_config):
    for extra, msg in ((["--rounds", "0"], "--rounds"), (["--budget-s", "-3"], "--budget-s"),
                       (["--budget-s", "soon"], "--budget-s"), (["--measure", "cycles"], "--measure"),
                       (["--baseline-env", "NOEQUALS"], "NAME=VALUE"),
                       (["--candidate-env", "1X=2"], "NAME=VALUE"), (["--frobnicate"], "unknown option")):
        r = compare(tmp_path / "bad", soft_config, SHADEBENCH, None, *extra)
        assert r.returncode == 2, (extra, r.stderr)
        assert msg in r.stderr and r.stderr.count("\n") == 1, (extra, r.stderr)
    r = subprocess.run([str(SHADEBENCH), "compare", "--out", str(tmp_path / "x"), "--baseline",
                        str(SHADEBENCH)], capture_output=True, text=True)
    assert r.returncode == 2 and "--config" in r.stderr
    r = subprocess.run([str(SHADEBENCH), "compare", "--help"], capture_output=True, text=True)
    assert r.returncode == 0 and "--budget-s" in r.stdout and "ABBA" in r.stdout


def test_a_missing_baseline_is_a_run_failure(tmp_path, soft_config):
    r = compare(tmp_path / "m", soft_config, tmp_path / "no-such-shadebench")
    assert r.returncode == 1 and "no-such-shadebench" in r.stderr, r.stderr


def test_a_crashing_baseline_is_a_run_failure_naming_its_stderr(tmp_path, soft_config):
    """One that dies at once, and one that greets as a worker and dies on its first cell."""
    crash = tmp_path / "crash.sh"
    crash.write_text("#!/bin/sh\necho 'segfault in shading' >&2\nkill -SEGV $$\n")
    crash.chmod(0o755)
    r = compare(tmp_path / "c1", soft_config, crash)
    assert r.returncode == 1 and "segfault in shading" in r.stderr and "SIGSEGV" in r.stderr, r.stderr
    late = tmp_path / "late.sh"
    late.write_text("#!/bin/sh\n"
                    f'[ "$1" = info ] && exec "{SHADEBENCH}" info\n'
                    'echo \'{"hello": "shadebench compare-worker", "protocol": 1}\'\n'
                    "read line\necho 'worker: out of luck' >&2\nexit 3\n")
    late.chmod(0o755)
    out = tmp_path / "c2"
    r = compare(out, soft_config, late)
    assert r.returncode == 1, r.stderr
    assert "baseline worker" in r.stderr and "exit status 3" in r.stderr, r.stderr
    assert str(out / "workers" / "baseline-t1.stderr") in r.stderr and "out of luck" in r.stderr


def test_an_old_shadebench_without_the_protocol_is_named(tmp_path, soft_config):
    old = tmp_path / "old.sh"
    old.write_text("#!/bin/sh\n"
                   f'[ "$1" = info ] && exec "{SHADEBENCH}" info\n'
                   "echo \"shadebench: unknown command '$1' (try --help)\" >&2\nexit 2\n")
    old.chmod(0o755)
    r = compare(tmp_path / "o", soft_config, old)
    assert r.returncode == 1 and "unknown command 'compare-worker'" in r.stderr, r.stderr
