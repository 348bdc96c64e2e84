"""gate.py's committed-baseline checks on small tables built here, with the exact rows,
numbers and verdicts worked out by hand (issue 18: in-process, so that mutmut attributes
them; test_gate.py runs the same checks over the fixture run)."""
from __future__ import annotations

import math
from pathlib import Path

import pandas as pd
import pytest

from conftest import SCRIPTS, run_main

import sys
sys.path.insert(0, str(SCRIPTS))
import gate  # noqa: E402
from gate import FAIL, INFO, NOTE, PASS, SKIP, Check  # noqa: E402

CELL = dict(backend="soft", device="cpu", interp="phong", scene="sphere", mesh_level="1",
            width="64", height="64", threads="2")
LABEL = "soft/phong/sphere/L1/64x64/t2"


def srow(**over) -> dict:
    return dict(CELL, ms_median=2.0, ms_min=2.0, ms_p90=2.0, error="") | over


def erow(**over) -> dict:
    return dict(CELL, reference="exact", rmse=0.5, max_abs=0.5, error="") | over


def run(summary=(), errors=(), meta=None) -> gate.Run:
    return gate.Run(Path("r"), pd.DataFrame(), pd.DataFrame(list(summary)),
                    pd.DataFrame(list(errors)), meta if meta is not None else
                    {"host": "h", "cpu": "c"})


# ------------------------------------------------------------------ fmt, cell_label

def test_fmt_four_significant_digits_and_dash_for_missing():
    assert gate.fmt(0.000123456) == "0.0001235"
    assert gate.fmt(2.0) == "2"
    assert gate.fmt(None) == "-"
    assert gate.fmt(math.nan) == "-"


def test_cell_label_names_level_device_and_reference():
    assert gate.cell_label(dict(CELL, reference="dense")) == LABEL + "/ref=dense"
    assert gate.cell_label(CELL, gate.CELL_COLS) == LABEL
    assert gate.cell_label(dict(CELL, mesh_level=""), gate.CELL_COLS) == \
        "soft/phong/sphere/Lnone/64x64/t2"
    assert gate.cell_label(dict(CELL, backend="lavapipe"), gate.CELL_COLS) == \
        "lavapipe/phong/sphere/L1/64x64/t2"
    assert gate.cell_label(dict(CELL, backend="vulkan", device="gpu0"), gate.CELL_COLS) == \
        "vulkan/phong/sphere/L1/64x64/t2@gpu0"


# ------------------------------------------------------------------ check_cells

def test_check_cells_missing_new_failed_fixed_rows():
    a, b = dict(scene="a"), dict(scene="b")
    base = run([srow(**a), srow(scene="c", error="old"), srow(scene="d", error="e1"),
                srow(scene="e")], [erow(**a)])
    cur = run([srow(**b), srow(scene="c"), srow(scene="d", error="e2"),
               srow(scene="e", error="boom")], [erow(**b)])
    lab = lambda s, ref="": f"soft/phong/{s}/L1/64x64/t2" + (f"/ref={ref}" if ref else "")
    assert gate.check_cells(base, cur) == [
        Check("missing cell", lab("a"), "absent", "present", FAIL),
        Check("new cell", lab("b"), "present", "not judged", NOTE),
        Check("fixed cell", lab("c"), "ok", "baseline: old", NOTE),
        Check("failed cell", lab("d"), "e2", "failed in baseline too", NOTE),
        Check("failed cell", lab("e"), "boom", "no error", FAIL),
        Check("missing error row", lab("a", "exact"), "absent", "present", FAIL),
        Check("new error row", lab("b", "exact"), "present", "not judged", NOTE),
    ]


def test_check_cells_sorts_each_kind():
    base = run([srow(scene="z"), srow(scene="a")], [])
    cur = run([], [])
    subjects = [c.subject for c in gate.check_cells(base, cur)]
    assert subjects == ["soft/phong/a/L1/64x64/t2", "soft/phong/z/L1/64x64/t2"]


# ------------------------------------------------------------------ check_accuracy

TOL = {"rmse": {"rel": 0.5, "abs": 0.01}}


@pytest.mark.parametrize("cv, verdict", [(0.75, PASS), (0.25, PASS), (0.5, PASS),
                                         (0.7500001, FAIL), (0.2499999, FAIL)])
def test_accuracy_band_is_closed_on_both_sides(cv, verdict):
    """base 0.5, rel 0.5, abs 0.01: limit max(0.75, 0.51) = 0.75, low min(0.25, 0.49) = 0.25."""
    got = gate.check_accuracy(run(errors=[erow()]), run(errors=[erow(rmse=cv)]), TOL)
    assert got == [Check("accuracy rmse", LABEL + "/ref=exact", gate.fmt(cv),
                         ">= 0.25, <= 0.75", verdict)]


def test_accuracy_absolute_floor_widens_the_band_near_zero():
    """base 0.001: rel gives [0.0005, 0.0015], the floor abs 0.25 gives [-0.249, 0.251]."""
    tol = {"rmse": {"rel": 0.5, "abs": 0.25}}
    got = gate.check_accuracy(run(errors=[erow(rmse=0.001)]), run(errors=[erow(rmse=0.25)]), tol)
    assert got == [Check("accuracy rmse", LABEL + "/ref=exact", "0.25", ">= -0.249, <= 0.251",
                         PASS)]


def test_accuracy_empty_values_and_failed_rows():
    tol = {"rmse": {"rel": 0.5, "abs": 0.01}, "max_abs": {"rel": 0.5, "abs": 0.01}}
    base = run(errors=[erow(scene="a", rmse=math.nan, max_abs=math.nan),
                       erow(scene="b", rmse=0.5, max_abs=math.nan),
                       erow(scene="c", rmse=0.5, error="x"),
                       erow(scene="d", rmse=0.5)])
    cur = run(errors=[erow(scene="a", rmse=math.nan, max_abs=math.nan),
                      erow(scene="b", rmse=math.nan, max_abs=0.3),
                      erow(scene="c", rmse=9.0),
                      erow(scene="d", rmse=0.5, error="y")])
    assert gate.check_accuracy(base, cur, tol) == [
        Check("accuracy rmse", "soft/phong/b/L1/64x64/t2/ref=exact", "empty", "0.5", FAIL),
        Check("accuracy max_abs", "soft/phong/b/L1/64x64/t2/ref=exact", "0.3",
              "baseline empty", NOTE),
    ]


# ------------------------------------------------------------------ check_ratios

def ratio_run(ea_ms: dict[str, float], phong_ms: dict[str, float]) -> gate.Run:
    rows = [srow(scene=s, interp="ea", ms_min=v) for s, v in ea_ms.items()]
    rows += [srow(scene=s, interp="phong", ms_min=v) for s, v in phong_ms.items()]
    rows += [srow(scene="x", interp="ea", ms_min=1.0, backend="lavapipe")]
    return run(rows)


def test_ratio_rows_print_each_group_and_the_geomean():
    """Groups a (phong 4 ms) and b (1 ms): a's ea/phong 2.0 -> 3.0 (x1.5), b's 1.0 -> 4.0
    (x4, printed, not in the mean: phong < 2 ms); c has no phong in the current run."""
    base = ratio_run({"a": 8.0, "b": 1.0, "c": 1.0}, {"a": 4.0, "b": 1.0, "c": 1.0})
    cur = ratio_run({"a": 12.0, "b": 4.0, "c": 1.0}, {"a": 4.0, "b": 1.0})
    spec = dict(backend="soft", num="ea", den="phong", min_ms=2)
    g = "soft/ea:phong/{}/L1/64x64/t2"
    assert gate.check_ratios(base, cur, [spec]) == [
        Check("ratio soft ea/phong", g.format("a"), "3.000 (baseline 2.000, x1.500)",
              "in the mean", INFO),
        Check("ratio soft ea/phong", g.format("b"), "4.000 (baseline 1.000, x4.000)",
              "phong < 2 ms", INFO),
        Check("ratio soft ea/phong", g.format("c"), "no ratio (cell missing or failed)", "-",
              SKIP),
        Check("ratio soft ea/phong", "geomean over 1 groups", "x1.500 of baseline",
              "information (gate --ab judges time)", INFO),
    ]


@pytest.mark.parametrize("max_increase, verdict", [(0.5, PASS), (0.499, FAIL)])
def test_a_judged_ratio_fails_above_one_plus_max_increase(max_increase, verdict):
    """Two groups x1.25 and x1.8: geometric mean exactly x1.5."""
    base = ratio_run({"a": 4.0, "b": 2.0}, {"a": 4.0, "b": 2.0})
    cur = ratio_run({"a": 5.0, "b": 3.6}, {"a": 4.0, "b": 2.0})
    spec = dict(name="mine", backend="soft", num="ea", den="phong",
                max_increase=max_increase)
    geo = gate.check_ratios(base, cur, [spec])[-1]
    assert geo == Check("ratio mine", "geomean over 2 groups", "x1.500 of baseline",
                        f"<= x{1 + max_increase:.3g}", verdict)


def test_ratio_with_no_group_over_min_ms_is_skipped():
    base = ratio_run({"a": 1.0}, {"a": 1.0})
    for spec, limit in ((dict(backend="soft", num="ea", den="phong", min_ms=1.5), "information"),
                        (dict(backend="soft", num="ea", den="phong", min_ms=1.5,
                              max_increase=0.25), "<= x1.25 of baseline")):
        assert gate.check_ratios(base, base, [spec])[-1] == Check(
            "ratio soft ea/phong", "geomean", "no group with phong >= 1.5 ms", limit, SKIP)


def test_ratio_stat_and_failed_cells():
    """stat = ms_median is used; a failed cell is not a ratio's numerator."""
    base = run([srow(interp="ea", ms_median=6.0), srow(interp="phong", ms_median=2.0),
                srow(scene="f", interp="ea", ms_median=1.0, error="bad"),
                srow(scene="f", interp="phong", ms_median=1.0)])
    spec = dict(backend="soft", num="ea", den="phong", stat="ms_median")
    rows = gate.check_ratios(base, base, [spec])
    assert [r.value for r in rows] == ["3.000 (baseline 3.000, x1.000)", "x1.000 of baseline"]
    assert gate.ratio_table(base.summary, "soft", "ea", "phong", "ms_median") == \
        {("soft", "cpu", "sphere", "1", "64", "64", "2")[:0] + ("soft", "cpu", "sphere", "1",
                                                                  "64", "64", "2"): 3.0}
    assert gate.den_ms(base.summary, "soft", "phong", "ms_median") == {
        ("soft", "cpu", "sphere", "1", "64", "64", "2"): 2.0,
        ("soft", "cpu", "f", "1", "64", "64", "2"): 1.0}


# ------------------------------------------------------------------ check_absolute

ABS = dict(enabled=True, stat="ms_min", max_slowdown=0.5, max_relative_slowdown=0.8,
           alpha=0.05, correction="holm", min_cells=6)
LIMIT = "x1.5, x1.8 over the host and p<0.05"


def host_row(x: str, backend: str = "lavapipe") -> Check:
    return Check("absolute time", "host shift",
                 f"x{x} ({backend}'s median cell, the backend that moved least)",
                 "the relative limit's base", INFO)


def abs_runs(factors: list[float], interp="phong", extra=(), host=1.0):
    """soft/`interp` cells slowed by `factors`, beside six lavapipe/gouraud cells slowed by
    `host` (the reference of the relative limit when it moved less)."""
    ref = [srow(backend="lavapipe", interp="gouraud", scene=f"r{i}") for i in range(6)]
    base = [srow(interp=interp, scene=f"s{i}", ms_min=1.0) for i in range(len(factors))]
    cur = [srow(interp=interp, scene=f"s{i}", ms_min=f) for i, f in enumerate(factors)]
    return (run(base + ref + list(extra)),
            run(cur + [r | {"ms_min": 2.0 * host} for r in ref] + list(extra)))


def test_absolute_six_cells_twice_as_slow_fail():
    """All six log ratios over the host's shift > 0: the exact one-sided Wilcoxon p is
    2^-6 = 0.015625, 0.03125 after Holm over the two groups (the reference's p is 1)."""
    base, cur = abs_runs([2.0] * 6)
    assert gate.check_absolute(base, cur, ABS, False) == [
        host_row("1.000"),
        Check("absolute time", "lavapipe/gouraud", "x1.000 over 6 cells, x1.000 over the host, "
              "p_holm=1", LIMIT, PASS),
        Check("absolute time", "soft/phong", "x2.000 over 6 cells, x2.000 over the host, "
              "p_holm=0.0312", LIMIT, FAIL)]


def test_absolute_a_slower_host_is_not_a_regression():
    """Stop 24's CI run: one build, run back to back, every group x1.54 slower. Over the
    host's shift nothing moved: all pass, with p 1."""
    base, cur = abs_runs([1.6] * 6, host=1.6)
    rows = gate.check_absolute(base, cur, ABS, False)
    assert rows[0] == host_row("1.600")
    assert [(r.value, r.verdict) for r in rows[1:]] == [
        ("x1.600 over 6 cells, x1.000 over the host, p_holm=1", PASS)] * 2


def test_absolute_host_is_the_backend_that_moved_least():
    base, cur = abs_runs([3.0] * 6, host=1.25)
    rows = gate.check_absolute(base, cur, ABS, False)
    assert rows[0] == host_row("1.250")
    assert rows[2] == Check("absolute time", "soft/phong", "x3.000 over 6 cells, x2.400 over "
                            "the host, p_holm=0.0312", LIMIT, FAIL)
    # The other way round: lavapipe slowed x3 and soft x1.25, so soft is the host's shift.
    base, cur = abs_runs([1.25] * 6, host=3.0)
    rows = gate.check_absolute(base, cur, ABS, False)
    assert rows[0] == host_row("1.250", "soft")
    assert rows[1] == Check("absolute time", "lavapipe/gouraud", "x3.000 over 6 cells, x2.400 "
                            "over the host, p_holm=0.0312", LIMIT, FAIL)
    assert rows[2].verdict == PASS


def test_absolute_needs_the_far_limit_the_relative_limit_and_significance():
    base, cur = abs_runs([1.4] * 6)  # significant, inside x1.5
    assert gate.check_absolute(base, cur, ABS, False)[2].verdict == PASS
    base, cur = abs_runs([2.0] * 6)  # outside x1.5, not significant at 0.01
    assert gate.check_absolute(base, cur, ABS | dict(alpha=0.01), False)[2].verdict == PASS
    base, cur = abs_runs([2.0] * 6)
    assert gate.check_absolute(base, cur, ABS | dict(max_slowdown=1.0), False)[2] == Check(
        "absolute time", "soft/phong", "x2.000 over 6 cells, x2.000 over the host, "
        "p_holm=0.0312", "x2, x1.8 over the host and p<0.05", PASS)
    base, cur = abs_runs([2.0] * 6, host=1.25)  # x2 outside x1.5, x1.6 over the host inside x1.8
    assert gate.check_absolute(base, cur, ABS, False)[2] == Check(
        "absolute time", "soft/phong", "x2.000 over 6 cells, x1.600 over the host, "
        "p_holm=0.0312", LIMIT, PASS)
    assert gate.check_absolute(base, cur, ABS | dict(max_relative_slowdown=0.5), False)[2] == \
        Check("absolute time", "soft/phong", "x2.000 over 6 cells, x1.600 over the host, "
              "p_holm=0.0312", "x1.5, x1.5 over the host and p<0.05", FAIL)


def test_absolute_unchanged_times_have_p_one_and_few_cells_skip():
    base, cur = abs_runs([1.0] * 6, extra=[srow(interp="ea", scene=f"e{i}") for i in range(5)])
    assert gate.check_absolute(base, cur, ABS | dict(correction="bh"), False) == [
        host_row("1.000"),
        Check("absolute time", "lavapipe/gouraud", "x1.000 over 6 cells, x1.000 over the host, "
              "p_bh=1", LIMIT, PASS),
        Check("absolute time", "soft/ea", "5 cells", ">= 6 cells", SKIP),
        Check("absolute time", "soft/phong", "x1.000 over 6 cells, x1.000 over the host, p_bh=1",
              LIMIT, PASS)]
    assert gate.check_absolute(base, cur, ABS | dict(min_cells=5), False)[2] == Check(
        "absolute time", "soft/ea", "x1.000 over 5 cells, x1.000 over the host, p_holm=1",
        LIMIT, PASS)


def test_absolute_holm_over_groups():
    """Two groups at p = 2^-6 each beside the reference (p 1): Holm makes both
    3 * 0.015625 = 0.0469."""
    b1, c1 = abs_runs([2.0] * 6, interp="ea")
    b2, c2 = abs_runs([2.0] * 6, interp="phong")
    base = run(list(b1.summary.to_dict("records")) + list(b2.summary.to_dict("records"))[:6])
    cur = run(list(c1.summary.to_dict("records")) + list(c2.summary.to_dict("records"))[:6])
    rows = gate.check_absolute(base, cur, ABS, False)
    assert [r.value for r in rows[2:]] == [
        "x2.000 over 6 cells, x2.000 over the host, p_holm=0.0469"] * 2
    assert [r.verdict for r in rows[2:]] == [FAIL, FAIL]
    assert gate.check_absolute(base, cur, ABS | dict(alpha=0.04), False)[2].verdict == PASS


def test_host_shift_is_the_smallest_backend_median():
    lr = pd.DataFrame({"backend": ["soft"] * 3 + ["lavapipe"] * 4,
                       "lr": [0.5, 0.1, 0.9, 0.2, 0.4, 0.3, 5.0]})
    assert gate.host_shift(lr) == ("lavapipe", pytest.approx(0.35))
    assert gate.host_shift(lr[lr["backend"] == "soft"]) == ("soft", pytest.approx(0.5))


def test_absolute_skips_when_off_elsewhere_or_empty():
    base, cur = abs_runs([2.0] * 6)
    assert gate.check_absolute(base, cur, ABS, True) == [
        Check("absolute time", "all groups", "disabled", "--no-absolute", SKIP)]
    assert gate.check_absolute(base, cur, ABS | dict(enabled=False), False) == [
        Check("absolute time", "all groups", "disabled", "absolute.enabled = false", SKIP)]
    other = run(cur.summary.to_dict("records"), meta={"host": "h2", "cpu": "c"})
    assert gate.check_absolute(base, other, ABS, False) == [
        Check("absolute time", "all groups", "different machine", "h/c vs h2/c", SKIP)]
    lacking = run(cur.summary.to_dict("records"), meta={"host": "h"})
    assert gate.check_absolute(base, lacking, ABS, False) == [
        Check("absolute time", "all groups", "different machine", "meta.json lacks host or cpu",
              SKIP)]
    assert gate.check_absolute(lacking, base, ABS, False)[0].limit == "meta.json lacks host or cpu"
    failed = run([r | {"error": "x"} for r in cur.summary.to_dict("records")])
    assert gate.check_absolute(base, failed, ABS, False) == [
        Check("absolute time", "all groups", "no cell in both runs", "-", SKIP)]


def test_same_machine_names_the_machine():
    assert gate.same_machine(run(meta={"host": "h", "cpu": "c"}),
                             run(meta={"host": "h", "cpu": "c"})) == (True, "h/c")


# ------------------------------------------------------------------ from mutmut's survivors

def test_check_cells_says_nothing_of_cells_fine_on_both_sides():
    base = run([srow(), srow(scene="f", error="x")], [erow()])
    assert gate.check_cells(base, base) == [
        Check("failed cell", "soft/phong/f/L1/64x64/t2", "x", "failed in baseline too", NOTE)]


def test_accuracy_goes_on_to_the_next_metric_after_an_empty_one():
    tol = {"rmse": {"rel": 0.5, "abs": 0.01}, "max_abs": {"rel": 0.5, "abs": 0.01}}
    both_empty = gate.check_accuracy(run(errors=[erow(rmse=math.nan)]),
                                     run(errors=[erow(rmse=math.nan, max_abs=0.9)]), tol)
    assert [(c.name, c.verdict) for c in both_empty] == [("accuracy max_abs", FAIL)]
    base_empty = gate.check_accuracy(run(errors=[erow(rmse=math.nan)]),
                                     run(errors=[erow(rmse=0.1, max_abs=0.9)]), tol)
    assert [(c.name, c.verdict) for c in base_empty] == [("accuracy rmse", NOTE),
                                                         ("accuracy max_abs", FAIL)]


def test_ratio_defaults_and_the_min_ms_edge():
    """Without stat the ratio is of ms_min; without min_ms every group is in the mean; a
    group whose den takes exactly min_ms is in it; a missing group before a present one
    and a spec without groups before another both go on."""
    base = ratio_run({"a": 1.0, "b": 0.5}, {"b": 0.25})
    assert gate.ratio_table(base.summary, "soft", "ea", "phong") == {
        ("soft", "cpu", "b", "1", "64", "64", "2"): 2.0}
    spec = dict(backend="soft", num="ea", den="phong")
    assert gate.check_ratios(base, base, [spec])[-1].subject == "geomean over 1 groups"
    base = ratio_run({"a": 2.0, "b": 2.0}, {"a": 1.0, "b": 1.0})
    cur = ratio_run({"b": 2.0}, {"a": 1.0, "b": 1.0})
    rows = gate.check_ratios(base, cur, [spec | dict(min_ms=1.0), spec | dict(min_ms=5.0),
                                         spec | dict(name="again", min_ms=0.5)])
    assert [(r.name, r.subject, r.verdict) for r in rows] == [
        ("ratio soft ea/phong", "soft/ea:phong/a/L1/64x64/t2", SKIP),
        ("ratio soft ea/phong", "soft/ea:phong/b/L1/64x64/t2", INFO),
        ("ratio soft ea/phong", "geomean over 1 groups", INFO),
        ("ratio soft ea/phong", "soft/ea:phong/a/L1/64x64/t2", SKIP),
        ("ratio soft ea/phong", "soft/ea:phong/b/L1/64x64/t2", INFO),
        ("ratio soft ea/phong", "geomean", SKIP),
        ("ratio again", "soft/ea:phong/a/L1/64x64/t2", SKIP),
        ("ratio again", "soft/ea:phong/b/L1/64x64/t2", INFO),
        ("ratio again", "geomean over 1 groups", INFO)]
    assert rows[1].limit == "in the mean" and rows[4].limit == "phong < 5 ms"


def test_unknown_correction_message():
    with pytest.raises(gate.BadInput) as e:
        gate.adjust_pvalues([0.1], "bonferroni")
    assert str(e.value) == "gate config: absolute.correction 'bonferroni' is not holm or bh"


def test_absolute_defaults_and_the_device_left_out_of_the_key():
    """A config with only the two limits and alpha: enabled, ms_min, Holm, 6 cells. The
    device is not part of a cell's key (a Vulkan device may be renamed between runs)."""
    base, cur = abs_runs([2.0] * 6)
    cfg = dict(max_slowdown=0.5, max_relative_slowdown=0.8, alpha=0.05)
    assert gate.check_absolute(base, cur, cfg, False)[2] == Check(
        "absolute time", "soft/phong", "x2.000 over 6 cells, x2.000 over the host, "
        "p_holm=0.0312", LIMIT, FAIL)
    renamed = run([r | {"device": "cpu2"} for r in cur.summary.to_dict("records")])
    assert gate.check_absolute(base, renamed, cfg, False)[2].verdict == FAIL
    five = run(cur.summary.to_dict("records")[:5] + cur.summary.to_dict("records")[6:])
    assert gate.check_absolute(base, five, cfg, False)[2].verdict == SKIP
    med = run([r | {"ms_median": 1.0} for r in cur.summary.to_dict("records")])
    # soft's ms_median 2 -> 1 where ms_min went 1 -> 2 (lavapipe's 2 -> 1 too)
    assert gate.check_absolute(base, med, cfg | dict(stat="ms_median"), False)[2].value.startswith(
        "x0.500 over 6 cells")
