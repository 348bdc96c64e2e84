#!/usr/bin/env python3
"""The CI performance and accuracy gate (issues 7 and 11). Two modes:

    gate.py --ab DIR [--config gate.toml]                     a `shadebench compare` run
    gate.py --baseline DIR_A --current DIR_B [--no-absolute]  two sweeps (committed baseline)

--ab judges an interleaved A/B comparison made on one machine (GATE.md):
  cells      a cell that fails on the candidate but not on the baseline is a regression;
             one the baseline cannot run (an interpolant, backend or scene newer than the
             pinned build: "unknown ...") is "not compared", named, and not in the exit code.
  accuracy   the candidate's error metrics against the baseline's, as below.
  time       one check per cell, per (backend, interp) and per backend. Each pair (a cell in
             a round, both sides) gives log(candidate/baseline) of the fastest timed frame;
             each cell's are winsorized; a check's observations are, per round, the mean
             over its cells. Its p-value is the always-valid one of the t-test e-process
             (a Bayes factor with the right-Haar prior on the scale: valid at every round
             at once, so the adaptive rounds of --budget-s keep its error rates), and its
             interval the confidence sequence that inverts it; Holm-corrected within each family
             (cells, interpolants, backends; alpha/3 each). regression: significant AND
             slower than the practical threshold; improvement: the mirror; pass: the
             interval excludes a slowdown of the threshold; inconclusive otherwise, with the
             minimum detectable effect this run achieved.
  instructions  with `compare --measure instructions`: a (backend, interp)'s or a backend's
             instructions per frame (geometric mean over cells of candidate/baseline)
             changing by more than [ab.instructions] threshold is a regression.
  Exit 0 pass, 1 regression, 2 bad input, 3 inconclusive (an interpolant's or a backend's
  check could not tell a threshold-size slowdown from none; cells only ever fail).

--baseline/--current judges a sweep against a committed one, possibly from another machine:
  cells      a cell (or a cell's error row) in the baseline but not in the current run, or
             a cell that newly failed, is a regression; new or fixed cells are notes.
  accuracy   each error metric of errors.csv may rise or fall by a relative tolerance, but
             only a change beyond an absolute floor counts (last-bit noise of another CPU or
             SIMD path). A fall fails too: an error that vanishes is as suspect as one that
             grows (RMSE divided by every pixel instead of the covered ones, issue 18).
  ratio      within-run time ratios (e.g. soft ea / soft phong ms_min), printed as
             information: across machines they move as much as the regressions they were
             meant to catch (x1.47 on a clean run), so only a [[ratio]] with max_increase
             is judged.
  absolute   only when both meta.json name the same host and cpu: per (backend, interp),
             the geometric mean over cells of current/baseline ms_min, judged far out:
             above 1 + max_slowdown, above 1 + max_relative_slowdown over the host's shift
             (the median cell of the backend that moved least), and significant by an
             exact one-sided Wilcoxon signed-rank test over the cells' ratios to that
             shift, Holm-corrected over the groups. The shift is printed as information.
  Exit 0 pass, 1 regression, 2 bad input.

Bad input (exit 2) is one line on stderr naming the file and the fault. The tables are
read by sweep_tables.py, the loader report.py uses too.
"""
from __future__ import annotations

import argparse
import sys
import tomllib
from pathlib import Path
from typing import Any

# The checks live in gate_checks.py (committed-baseline mode, the Check row and verdicts)
# and gate_ab.py (A/B mode); every name is re-exported here, so `gate.X` is the one way in.
from gate_ab import (PAIR_KEY, _tuning, cs_log_evalue, cs_pvalue, cs_half_width, winsorize,
                     ab_log_ratios, Series, family_series, judge_family, check_ab_time,
                     check_ab_instructions, check_ab_cells, check_ab_accuracy, run_ab_gate)  # noqa: F401
from gate_checks import (PASS, FAIL, NOTE, SKIP, INFO, INCONCLUSIVE, IMPROVEMENT,
                         NOT_COMPARED, VERDICTS, Check, fmt, _keyed, check_cells,
                         check_accuracy, ratio_table, check_ratios, den_ms, same_machine,
                         adjust_pvalues, host_shift, check_absolute)  # noqa: F401
from sweep_tables import (CELL_COLS, ERROR_KEY, NUMERIC_COLS, SIDES, BadInput,  # noqa: F401
                          Comparison, Run, cell_label, load_comparison, load_run, read_text)


# ---------------------------------------------------------------------------------------
# Config and CLI


DEFAULT_CONFIG = Path(__file__).with_name("gate.toml")


def load_config(path: Path) -> dict[str, Any]:
    text = read_text(path)  # BadInput for a missing, unreadable or binary file (issue 16)
    try:
        cfg = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise BadInput(f"{path}: malformed TOML ({exc})") from None
    for metric, tol in cfg.get("accuracy", {}).items():
        if metric not in NUMERIC_COLS["errors.csv"]:
            raise BadInput(f"{path}: accuracy.{metric} is not an errors.csv metric")
        if not isinstance(tol, dict) or set(tol) != {"rel", "abs"}:
            raise BadInput(f"{path}: accuracy.{metric} needs exactly rel and abs")
    for i, spec in enumerate(cfg.get("ratio", [])):
        lacking = {"backend", "num", "den"} - set(spec)
        if lacking:
            raise BadInput(f"{path}: ratio[{i}] lacks {', '.join(sorted(lacking))}")
    absolute = cfg.get("absolute", {})
    if absolute.get("enabled", True):
        lacking = {"max_slowdown", "max_relative_slowdown", "alpha"} - set(absolute)
        if lacking:
            raise BadInput(f"{path}: absolute lacks {', '.join(sorted(lacking))}")
    ab = cfg.get("ab")
    if not isinstance(ab, dict):
        raise BadInput(f"{path}: missing table [ab]")
    for key, lo, hi in (("alpha", 1e-9, 0.5), ("threshold", 1e-4, 10.0), ("cell_threshold", 1e-4, 10.0),
                        ("tight_at_rounds", 1, 1e6), ("min_rounds", 2, 1e6), ("winsorize_k", 0.5, 1e9)):
        v = ab.get(key)
        if not isinstance(v, (int, float)) or isinstance(v, bool) or not lo <= v <= hi:
            raise BadInput(f"{path}: ab.{key} must be a number in [{lo:g}, {hi:g}], got {v!r}")
    instr = ab.get("instructions")
    if not isinstance(instr, dict) or not isinstance(instr.get("threshold"), (int, float)) \
            or not 0 < instr["threshold"] < 1:
        raise BadInput(f"{path}: ab.instructions.threshold must be a number in (0, 1)")
    return cfg


def run_gate(base: Run, cur: Run, cfg: dict[str, Any], no_absolute: bool) -> list[Check]:
    return (check_cells(base, cur)
            + check_accuracy(base, cur, cfg.get("accuracy", {}))
            + check_ratios(base, cur, cfg.get("ratio", []))
            + check_absolute(base, cur, cfg.get("absolute", {}), no_absolute))


def print_checks(checks: list[Check], only_failures: bool, out=None) -> None:
    """To out, or (None) to the sys.stdout of the moment (print's own default)."""
    shown = [c for c in checks if c.verdict == FAIL] if only_failures else checks
    head = Check("check", "subject", "value", "limit", "verdict")
    rows = [head] + shown
    widths = [max(len(getattr(r, f)) for r in rows) for f in ("name", "subject", "value", "limit")]
    for r in rows:
        cols = (r.name, r.subject, r.value, r.limit)
        print("  ".join(c.ljust(w) for c, w in zip(cols, widths)) + "  " + r.verdict, file=out)


def summarize(checks: list[Check], ab: bool) -> tuple[str, int]:
    counts = {v: sum(c.verdict == v for c in checks) for v in VERDICTS}
    open_checks = [c for c in checks if c.verdict == INCONCLUSIVE
                   and not c.name.endswith(" cell")]
    if counts[FAIL]:
        word, code = "REGRESSION", 1
    elif ab and open_checks:
        word, code = "INCONCLUSIVE", 3
    else:
        word, code = "PASS", 0
    parts = [f"{counts[PASS]} pass", f"{counts[FAIL]} FAIL"]
    if ab:
        parts += [f"{counts[INCONCLUSIVE]} inconclusive ({len(open_checks)} of interpolants or "
                  f"backends)", f"{counts[IMPROVEMENT]} improvement"]
    parts += [f"{counts[NOTE]} note", f"{counts[SKIP]} skip", f"{counts[INFO]} info (not judged)"]
    if counts[NOT_COMPARED]:
        parts.append(f"{counts[NOT_COMPARED]} not compared (new to the candidate: move the pin "
                     "to judge them)")
    return f"gate: {len(checks)} rows: {', '.join(parts)} -> {word}", code


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--ab", type=Path, metavar="DIR",
                    help="judge a `shadebench compare` directory (the A/B mode)")
    ap.add_argument("--baseline", type=Path, help="the reference run's DIR")
    ap.add_argument("--current", type=Path, help="the run to judge")
    ap.add_argument("--config", type=Path, default=DEFAULT_CONFIG,
                    help=f"thresholds (default {DEFAULT_CONFIG.name} beside this script)")
    ap.add_argument("--no-absolute", action="store_true",
                    help="skip absolute time checks even on the same machine")
    ap.add_argument("--only-failures", action="store_true", help="print only FAIL rows")
    args = ap.parse_args(argv)
    if args.ab is not None and (args.baseline or args.current or args.no_absolute):
        ap.error("--ab takes no --baseline, --current or --no-absolute")
    if args.ab is None and not (args.baseline and args.current):
        ap.error("give --ab DIR, or --baseline DIR_A and --current DIR_B")
    try:
        cfg = load_config(args.config)
        if args.ab is not None:
            checks = run_ab_gate(load_comparison(args.ab), cfg)
        else:
            checks = run_gate(load_run(args.baseline), load_run(args.current), cfg,
                              args.no_absolute)
    except BadInput as exc:
        print(f"gate: bad input: {exc}", file=sys.stderr)
        return 2
    except (AttributeError, KeyError, TypeError, ValueError) as exc:  # a config of the wrong shape
        print(f"gate: bad input: {args.config}: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 2
    print_checks(checks, args.only_failures)
    line, code = summarize(checks, args.ab is not None)
    print(line)
    return code


if __name__ == "__main__":
    sys.exit(main())
