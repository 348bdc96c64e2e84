"""The gate's checks and their verdicts (split from gate.py, which documents both modes
and holds the CLI): the Check row, the verdict names, and the committed-baseline mode's
checks (cells, accuracy, within-run ratios, absolute times). gate_ab.py holds the A/B
mode's; both use check_accuracy and adjust_pvalues from here."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from sweep_tables import CELL_COLS, ERROR_KEY, BadInput, Run, cell_label

# ---------------------------------------------------------------------------------------
# Checks


PASS, FAIL, NOTE, SKIP, INFO = "pass", "FAIL", "note", "skip", "info"
INCONCLUSIVE, IMPROVEMENT = "inconclusive", "improvement"
NOT_COMPARED = "not compared"
VERDICTS = (PASS, FAIL, INCONCLUSIVE, IMPROVEMENT, NOTE, SKIP, INFO, NOT_COMPARED)


@dataclass
class Check:
    name: str
    subject: str
    value: str
    limit: str
    verdict: str


def fmt(x: float) -> str:
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.4g}"


def _keyed(df: pd.DataFrame, key: list[str]) -> dict[tuple, pd.Series]:
    return {tuple(row[k] for k in key): row for _, row in df.iterrows()}


def check_cells(base: Run, cur: Run) -> list[Check]:
    checks: list[Check] = []
    for table, key in (("summary.csv", CELL_COLS), ("errors.csv", ERROR_KEY)):
        b = _keyed(base.summary if table == "summary.csv" else base.errors, key)
        c = _keyed(cur.summary if table == "summary.csv" else cur.errors, key)
        what = "cell" if table == "summary.csv" else "error row"
        for k in sorted(b.keys() - c.keys()):
            checks.append(Check("missing " + what, cell_label(b[k], key), "absent",
                                "present", FAIL))
        for k in sorted(c.keys() - b.keys()):
            checks.append(Check("new " + what, cell_label(c[k], key), "present",
                                "not judged", NOTE))
        for k in sorted(b.keys() & c.keys()):
            be, ce = b[k]["error"], c[k]["error"]
            if ce and not be:
                checks.append(Check("failed " + what, cell_label(c[k], key), ce, "no error",
                                    FAIL))
            elif ce and be:
                checks.append(Check("failed " + what, cell_label(c[k], key), ce,
                                    "failed in baseline too", NOTE))
            elif be and not ce:
                checks.append(Check("fixed " + what, cell_label(c[k], key), "ok",
                                    f"baseline: {be}", NOTE))
    return checks


def check_accuracy(base: Run, cur: Run, tolerances: dict[str, dict[str, float]]) -> list[Check]:
    checks: list[Check] = []
    b, c = _keyed(base.errors, ERROR_KEY), _keyed(cur.errors, ERROR_KEY)
    for k in sorted(b.keys() & c.keys()):
        if b[k]["error"] or c[k]["error"]:
            continue
        for metric, tol in tolerances.items():
            bv, cv = float(b[k][metric]), float(c[k][metric])
            name = f"accuracy {metric}"
            if math.isnan(bv) and math.isnan(cv):
                continue  # e.g. the angle columns of gouraud
            if math.isnan(cv):
                checks.append(Check(name, cell_label(c[k]), "empty", fmt(bv), FAIL))
                continue
            if math.isnan(bv):
                checks.append(Check(name, cell_label(c[k]), fmt(cv), "baseline empty", NOTE))
                continue
            # Both ways: an error that vanishes (a metric over the wrong pixels, a
            # reference compared with itself) is as suspect as one that grows.
            limit = max(bv * (1.0 + tol["rel"]), bv + tol["abs"])
            low = min(bv * (1.0 - tol["rel"]), bv - tol["abs"])
            checks.append(Check(name, cell_label(c[k]), fmt(cv),
                                f">= {fmt(low)}, <= {fmt(limit)}",
                                PASS if low <= cv <= limit else FAIL))
    return checks


def ratio_table(summary: pd.DataFrame, backend: str, num: str, den: str,
                stat: str = "ms_min") -> dict[tuple, float]:
    """stat(num) / stat(den) per group of cells differing only in interp. The default is
    the fastest timed frame: interference from other work only ever slows a frame down,
    so the minimum is the steadiest estimate of a cell's own cost."""
    ok = summary[(summary["error"] == "") & (summary["backend"] == backend)]
    group = [c for c in CELL_COLS if c != "interp"]
    n = ok[ok["interp"] == num].set_index(group)[stat]
    d = ok[ok["interp"] == den].set_index(group)[stat]
    both = n.index.intersection(d.index)
    return {k: float(n[k] / d[k]) for k in both}


def check_ratios(base: Run, cur: Run, ratios: list[dict[str, Any]]) -> list[Check]:
    """One row per ratio: the geometric mean, over the groups of cells whose denominator
    takes at least min_ms in the baseline, of current/baseline ratio. The groups are
    chosen on the baseline alone, so scaling the current run's times (another machine's
    speed) cannot change which groups are averaged. Judged only where the [[ratio]] sets
    max_increase; otherwise (gate.toml's choice) printed as information, because across
    machines the geometric mean moved by x1.47 on a clean run, as much as a regression.
    Each group is also printed, as an `info` row."""
    checks: list[Check] = []
    group = [c for c in CELL_COLS if c != "interp"]
    for spec in ratios:
        label = spec.get("name") or f"{spec['backend']} {spec['num']}/{spec['den']}"
        stat = spec.get("stat", "ms_min")
        rb = ratio_table(base.summary, spec["backend"], spec["num"], spec["den"], stat)
        rc = ratio_table(cur.summary, spec["backend"], spec["num"], spec["den"], stat)
        db = den_ms(base.summary, spec["backend"], spec["den"], stat)
        min_ms = float(spec.get("min_ms", 0.0))
        judge = "max_increase" in spec
        limit = 1.0 + float(spec["max_increase"]) if judge else math.nan
        logs: list[float] = []
        for k in sorted(rb.keys()):
            row = dict(zip(group, k), interp=f"{spec['num']}:{spec['den']}")
            subject = cell_label(row, CELL_COLS)
            if k not in rc:
                checks.append(Check(f"ratio {label}", subject, "no ratio (cell missing or "
                                    "failed)", "-", SKIP))
                continue
            rel = rc[k] / rb[k]
            judged = db[k] >= min_ms  # k is a group of the baseline's, so its den is there
            if judged:
                logs.append(math.log(rel))
            checks.append(Check(f"ratio {label}", subject,
                                f"{rc[k]:.3f} (baseline {rb[k]:.3f}, x{rel:.3f})",
                                "in the mean" if judged else f"{spec['den']} < {min_ms:g} ms",
                                INFO))
        if not logs:
            checks.append(Check(f"ratio {label}", "geomean", f"no group with {spec['den']} "
                                f">= {min_ms:g} ms", f"<= x{limit:.3g} of baseline" if judge
                                else "information", SKIP))
            continue
        gm = math.exp(sum(logs) / len(logs))
        if judge:
            checks.append(Check(f"ratio {label}", f"geomean over {len(logs)} groups",
                                f"x{gm:.3f} of baseline", f"<= x{limit:.3g}",
                                PASS if gm <= limit else FAIL))
        else:
            checks.append(Check(f"ratio {label}", f"geomean over {len(logs)} groups",
                                f"x{gm:.3f} of baseline", "information (gate --ab judges time)",
                                INFO))
    return checks


def den_ms(summary: pd.DataFrame, backend: str, den: str, stat: str) -> dict[tuple, float]:
    ok = summary[(summary["error"] == "") & (summary["backend"] == backend)]
    group = [c for c in CELL_COLS if c != "interp"]
    d = ok[ok["interp"] == den].set_index(group)[stat]
    return {k: float(v) for k, v in d.items()}


def same_machine(base: Run, cur: Run) -> tuple[bool, str]:
    keys = ("host", "cpu")
    bm = tuple(str(base.meta.get(k, "")) for k in keys)
    cm = tuple(str(cur.meta.get(k, "")) for k in keys)
    if not all(bm) or not all(cm):
        return False, "meta.json lacks host or cpu"
    if bm != cm:
        return False, f"{'/'.join(bm)} vs {'/'.join(cm)}"
    return True, "/".join(bm)


def adjust_pvalues(p: list[float], method: str) -> list[float]:
    """Holm step-down or Benjamini-Hochberg step-up adjusted p-values, in input order."""
    m = len(p)
    order = sorted(range(m), key=lambda i: p[i])
    adj = [1.0] * m
    if method == "holm":
        running = 0.0
        for rank, i in enumerate(order):
            running = max(running, min(1.0, (m - rank) * p[i]))
            adj[i] = running
    elif method == "bh":
        running = 1.0
        for rank in range(m - 1, -1, -1):
            i = order[rank]
            running = min(running, p[i] * m / (rank + 1))
            adj[i] = min(1.0, running)
    else:
        raise BadInput(f"gate config: absolute.correction {method!r} is not holm or bh")
    return adj


def host_shift(lr: pd.DataFrame) -> tuple[str, float]:
    """The host's own change of speed between two whole runs, as seen in their cells' log
    ratios (`lr`: backend, lr): per backend the median over its cells, and of those the
    smallest, named. Back-to-back runs of one build on a shared machine move every group
    alike by up to x1.56 (a CI run); a fault in this project's code moves one backend or
    some interpolants, so the backend that moved least stands for the host. A fault that
    slows both backends alike looks like a slower host here (gate --ab, interleaved, sees
    it), as does one that slows the only backend of a one-backend run."""
    med = lr.groupby("backend", sort=True)["lr"].median()
    backend = str(med.idxmin())
    return backend, float(med[backend])


def check_absolute(base: Run, cur: Run, cfg: dict[str, Any], forced_off: bool) -> list[Check]:
    """Same machine only. Per (backend, interp): the geometric mean over its cells of
    current/baseline ms_min, absolute and over the host's shift (host_shift), and an
    exact one-sided Wilcoxon signed-rank test of the per-cell log ratios over the host's
    shift (p as small as 2^-cells, so Holm over the groups can fire: the old per-cell
    Mann-Whitney on 10 frames a side could not go below 9.1e-5, 0.0128 after Holm over 140
    cells). A group fails when it is more than 1 + max_slowdown slower than the baseline,
    more than 1 + max_relative_slowdown slower than the host's shift, and the
    Holm-corrected p is below alpha. Whole runs of one build on a shared machine moved
    groups by x0.52-x1.91 and by up to x1.74 over the host's shift (gate.toml), so both
    limits are far out; small slowdowns are gate --ab's job."""
    from scipy.stats import wilcoxon  # only this check needs scipy

    if forced_off or not cfg.get("enabled", True):
        why = "--no-absolute" if forced_off else "absolute.enabled = false"
        return [Check("absolute time", "all groups", "disabled", why, SKIP)]
    same, why = same_machine(base, cur)
    if not same:
        return [Check("absolute time", "all groups", "different machine", why, SKIP)]
    stat = str(cfg.get("stat", "ms_min"))
    key = [c for c in CELL_COLS if c != "device"]
    ok_b = base.summary[base.summary["error"] == ""].set_index(key)
    ok_c = cur.summary[cur.summary["error"] == ""].set_index(key)
    both = pd.DataFrame(index=ok_b.index.intersection(ok_c.index)).reset_index()
    if both.empty:
        return [Check("absolute time", "all groups", "no cell in both runs", "-", SKIP)]
    idx = pd.MultiIndex.from_frame(both[key])
    both["lr"] = np.log(ok_c.loc[idx, stat].to_numpy(float) / ok_b.loc[idx, stat].to_numpy(float))
    host_backend, h = host_shift(both)
    min_cells = int(cfg.get("min_cells", 6))
    rows, pvals = [], []
    for (backend, interp), g in both.groupby(["backend", "interp"], sort=True):
        lr = g["lr"].to_numpy(float)
        if len(lr) < min_cells:
            rows.append((f"{backend}/{interp}", None, None, len(lr), None))
            continue
        rel = lr - h
        p = float(wilcoxon(rel, alternative="greater", method="exact").pvalue) if np.any(rel) else 1.0
        rows.append((f"{backend}/{interp}", float(np.exp(lr.mean())), float(np.exp(rel.mean())),
                     len(lr), p))
        pvals.append(p)
    method = str(cfg.get("correction", "holm"))
    padj = iter(adjust_pvalues(pvals, method)) if pvals else iter(())
    limit, alpha = 1.0 + float(cfg["max_slowdown"]), float(cfg["alpha"])
    rel_limit = 1.0 + float(cfg["max_relative_slowdown"])
    checks = [Check("absolute time", "host shift", f"x{math.exp(h):.3f} ({host_backend}'s "
                    "median cell, the backend that moved least)", "the relative limit's base", INFO)]
    for subject, gm, rel, n, p in rows:
        if gm is None:
            checks.append(Check("absolute time", subject, f"{n} cells", f">= {min_cells} cells", SKIP))
            continue
        pa = next(padj)
        bad = gm > limit and rel > rel_limit and pa < alpha
        checks.append(Check("absolute time", subject, f"x{gm:.3f} over {n} cells, x{rel:.3f} "
                            f"over the host, p_{method}={pa:.3g}",
                            f"x{limit:.3g}, x{rel_limit:.3g} over the host and p<{alpha:g}",
                            FAIL if bad else PASS))
    return checks
