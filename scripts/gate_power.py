#!/usr/bin/env python3
"""The A/B gate's power, measured on real code changes (issue 11; GATE.md).

    PY scripts/gate_power.py build      [--work DIR]         build every variant
    PY scripts/gate_power.py calibrate  [--rounds N]         each variant's true slowdown
    PY scripts/gate_power.py trials     [--trials N] [--only NAME ...] [--extra-load K]
    PY scripts/gate_power.py rejudge                         the kept trials by today's gate.py
    PY scripts/gate_power.py table                           GATE.md's tables from the CSVs

A driver, not a reader (scripts/README.md): it builds, runs `shadebench compare` and
`scripts/gate.py --ab`, and writes results/gate-power/{calibration,trials}.csv and the
tables between the markers in GATE.md.

Variants are the project built with -DSB_GATE_SLOWDOWN=SITE=N (pipelines/soft/
gate_slowdown.h, spirv/phong.frag): a calibrated extra loop in the soft phong or gouraud
span kernel, in every soft row (the whole backend), or in lavapipe's phong fragment shader,
and nothing else. `calibrate` measures each variant's true slowdown against the default
build with many interleaved rounds (fixed rounds, no budget) and, for the soft variants,
with instruction counts. `trials` runs the CI gate (bench/sweeps/gate-ab.toml with the
budget of scripts/test.sh) N times per scenario and records each verdict, its duration and
the machine's load average; --extra-load K adds K busy processes for the whole run.
"""
from __future__ import annotations

import argparse
import csv
import datetime as dt
import hashlib
import os
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCRIPTS = ROOT / "scripts"
GATE_CONFIG = ROOT / "bench" / "sweeps" / "gate-ab.toml"
INSTR_CONFIG = ROOT / "bench" / "sweeps" / "gate-instructions.toml"
RESULTS = ROOT / "results" / "gate-power"
GATE_MD = ROOT / "GATE.md"
DEFAULT_WORK = ROOT / "build" / "gate-power"
ICD = "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json"
BUDGET_S = 90  # scripts/test.sh's --budget-s

# name -> (SB_GATE_SLOWDOWN, the check it should trip, what it is meant to be)
VARIANTS: dict[str, tuple[str, str, str]] = {
    "soft-phong-10": ("SOFT_PHONG=25", "time interp soft/phong", "+10% soft phong"),
    "soft-phong-5": ("SOFT_PHONG=16", "time interp soft/phong", "+5% soft phong"),
    "soft-gouraud-10": ("SOFT_GOURAUD=11", "time interp soft/gouraud", "+10% soft gouraud"),
    "lvp-phong-10": ("LVP_PHONG=4", "time interp lavapipe/phong", "+10% lavapipe phong"),
    "lvp-phong-5": ("LVP_PHONG=2", "time interp lavapipe/phong", "+5% lavapipe phong"),
    "soft-all-10": ("SOFT_ALL=12", "time backend soft", "+10% the whole soft backend"),
    "soft-phong-instr-1": ("SOFT_PHONG=1", "instructions interp soft/phong", "+1% soft phong instructions"),
    "soft-phong-40": ("SOFT_PHONG=90", "time interp soft/phong", "x1.4 soft phong (tests/scripts)"),
    # no check to trip: the code is unchanged, only where it sits (GATE.md, "Code layout")
    "layout-16": ("LAYOUT_PAD=16", "", "every function after main.o moved, no code changed"),
}

# scenario -> (candidate variant or "" for the default build, measure, goal kind)
#   none:    no regression may be flagged
#   flag:    the target check must FAIL (and name it)
#   no-pass: the target check must FAIL or be inconclusive, never pass
SCENARIOS: dict[str, tuple[str, str, str]] = {
    "same": ("", "time", "none"),
    "layout": ("layout-16", "time", "none"),
    "soft-phong-10": ("soft-phong-10", "time", "flag"),
    "lvp-phong-10": ("lvp-phong-10", "time", "flag"),
    "soft-gouraud-10": ("soft-gouraud-10", "time", "flag"),
    "lvp-phong-5": ("lvp-phong-5", "time", "no-pass"),
    "soft-phong-5": ("soft-phong-5", "time", "no-pass"),
    "soft-all-10": ("soft-all-10", "time", "flag"),
    "instr-same": ("", "instructions", "none"),
    "instr-soft-phong-1": ("soft-phong-instr-1", "instructions", "flag"),
}


def log(msg: str) -> None:
    print(f"gate_power: {msg}", file=sys.stderr, flush=True)


def run(cmd: list[str], **kw) -> subprocess.CompletedProcess:
    env = dict(os.environ, VK_DRIVER_FILES=os.environ.get("VK_DRIVER_FILES", ICD))
    return subprocess.run([str(c) for c in cmd], env=env, text=True, **kw)


BASE = ROOT / "build" / "shadebench"  # --base: the default build (baseline, and runs compare)


def exe(work: Path, variant: str) -> Path:
    return BASE if not variant else work / f"var-{variant}" / "shadebench"


def build(work: Path, names: list[str]) -> None:
    for name in names:
        spec = VARIANTS[name][0]
        out = work / f"var-{name}"
        log(f"building {name} ({spec}) in {out}")
        r = run(["cmake", "-S", ROOT, "-B", out, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                 "-DSB_TESTS=OFF", f"-DSB_GATE_SLOWDOWN={spec}"], capture_output=True)
        if r.returncode:
            sys.exit(f"gate_power: cmake failed for {name}:\n{r.stderr}")
        r = run(["cmake", "--build", out, "-j2", "--target", "shadebench"], capture_output=True)
        if r.returncode:
            sys.exit(f"gate_power: build failed for {name}:\n{r.stdout[-3000:]}")


def gate_rows(out_dir: Path) -> tuple[int, list[list[str]], str]:
    """gate.py --ab's exit code, its rows split on 2+ spaces, and its summary line."""
    r = run([sys.executable, SCRIPTS / "gate.py", "--ab", out_dir], capture_output=True)
    lines = r.stdout.strip().splitlines()
    rows = [re.split(r"\s{2,}", l.strip()) for l in lines[1:-1]]
    return r.returncode, rows, (lines[-1] if lines else r.stderr.strip())


def compare(out: Path, base: Path, cand: Path, config: Path, measure: str,
            rounds: int | None, budget: float | None) -> float:
    cmd = [BASE, "compare", "--config", config, "--out", out,
           "--baseline", base, "--candidate", cand, "--measure", measure]
    if rounds:
        cmd += ["--rounds", str(rounds)]
    if budget:
        cmd += ["--budget-s", str(budget)]
    t0 = time.monotonic()
    r = run(cmd, capture_output=True)
    if r.returncode:
        sys.exit(f"gate_power: compare failed ({r.returncode}):\n{r.stderr[-3000:]}")
    return time.monotonic() - t0


def ratio_of(rows: list[list[str]], check: str) -> tuple[str, str, str]:
    """(estimate, interval, verdict) of the row `check subject` ('time interp soft/phong')."""
    name, subject = check.rsplit(" ", 1)
    for r in rows:
        if len(r) >= 5 and r[0] == name and r[1] == subject:
            m = re.match(r"x([0-9.]+)(?: \[([0-9.]+), ([0-9.]+)\])?", r[2])
            if m:
                iv = f"[{m.group(2)}, {m.group(3)}]" if m.group(2) else ""
                return m.group(1), iv, r[-1]
            return "", "", r[-1]
    return "", "", "absent"


def cmd_calibrate(args) -> None:
    RESULTS.mkdir(parents=True, exist_ok=True)
    path = RESULTS / "calibration.csv"
    fields = ["variant", "spec", "meant", "measure", "rounds", "check", "ratio", "interval",
              "seconds", "loadavg_start", "date"]
    new = not path.exists()
    with path.open("a", newline="") as f:
        w = csv.DictWriter(f, fields)
        if new:
            w.writeheader()
        for name in args.only or [v for v in VARIANTS if VARIANTS[v][1]]:
            spec, check, meant = VARIANTS[name]
            if not check:  # a layout variant: nothing to calibrate, its true slowdown is none
                log(f"{name}: no check to calibrate ({meant})")
                continue
            backend = "lavapipe" if "LVP" in spec else "soft"
            for measure in (["time", "instructions"] if backend == "soft" else ["time"]):
                cfg = args.work / f"calibrate-{backend}-{measure}.toml"
                write_config(cfg, backend, measure)
                out = args.work / f"cal-{name}-{measure}"
                subprocess.run(["rm", "-rf", str(out)])
                load = os.getloadavg()[0]
                secs = compare(out, exe(args.work, ""), exe(args.work, name), cfg, measure,
                               args.rounds if measure == "time" else 1, None)
                _, rows, _ = gate_rows(out)
                kind = "instructions" if measure == "instructions" else "time"
                checks = [kind + " " + check.split(" ", 1)[1]]
                if f"{kind} backend {backend}" not in checks:
                    checks.append(f"{kind} backend {backend}")
                for c in checks:
                    ratio, iv, _ = ratio_of(rows, c)
                    w.writerow(dict(variant=name, spec=spec, meant=meant, measure=measure,
                                    rounds=args.rounds if measure == "time" else 1, check=c,
                                    ratio=ratio, interval=iv, seconds=f"{secs:.0f}",
                                    loadavg_start=f"{load:.2f}",
                                    date=dt.datetime.utcnow().strftime("%Y-%m-%dT%H:%M:%SZ")))
                    f.flush()
                    log(f"{name} {measure}: {c} x{ratio} {iv}")


def write_config(path: Path, backend: str, measure: str) -> None:
    """The gate config for one backend (instructions: the instruction config's frames)."""
    src = (INSTR_CONFIG if measure == "instructions" else GATE_CONFIG).read_text()
    src = src.replace('backends = ["soft", "lavapipe"]', f'backends = ["{backend}"]')
    src = src.replace('"../../meshes/', f'"{ROOT}/meshes/')
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(src)


def busy_loops(k: int) -> list[subprocess.Popen]:
    return [subprocess.Popen(["sh", "-c", "while :; do :; done"]) for _ in range(k)]


def cmd_trials(args) -> None:
    RESULTS.mkdir(parents=True, exist_ok=True)
    path = RESULTS / "trials.csv"
    fields = ["scenario", "trial", "measure", "goal", "target", "exit", "summary", "target_ratio",
              "target_interval", "target_verdict", "other_fails", "seconds", "rounds_max",
              "ended_by", "loadavg_start", "loadavg_end", "extra_load", "date",
              "restart_every", "lavapipe_ratio", "spec", "build"]
    migrate(path, fields)
    build_id = hashlib.sha256(BASE.read_bytes()).hexdigest()[:12]  # the baseline executable
    new = not path.exists()
    done: dict[str, int] = {}  # trials already recorded per scenario: numbering continues
    if not new:
        for r in csv.DictReader(path.open()):
            done[r["scenario"]] = done.get(r["scenario"], 0) + 1
    loads = busy_loops(args.extra_load)
    try:
        with path.open("a", newline="") as f:
            w = csv.DictWriter(f, fields)
            if new:
                w.writeheader()
            for _ in range(args.trials):
                for name in args.only or list(SCENARIOS):
                    variant, measure, goal = SCENARIOS[name]
                    target = VARIANTS[variant][1] if variant else ""
                    trial = done.get(name, 0)
                    done[name] = trial + 1
                    out = args.work / f"trial-{name}-{trial}"  # kept: gate.py can re-judge it
                    subprocess.run(["rm", "-rf", str(out)])
                    load0 = os.getloadavg()[0]
                    config = INSTR_CONFIG if measure == "instructions" else GATE_CONFIG
                    secs = compare(out, exe(args.work, ""), exe(args.work, variant), config,
                                   measure, None, BUDGET_S if measure == "time" else None)
                    j = judged(out, target)
                    meta = (out / "meta.json").read_text()
                    ended = re.search(r'"ended_by": "(\w+)"', meta)
                    rmax = 0
                    with (out / "pairs.csv").open() as pf:
                        for row in csv.DictReader(pf):
                            rmax = max(rmax, int(row["round"]) + 1)
                    re_every = re.search(r'"restart_every": (\d+)', meta)
                    rec = dict(scenario=name, trial=trial, measure=measure, goal=goal,
                               target=target, **j, seconds=f"{secs:.0f}",
                               rounds_max=rmax, ended_by=ended.group(1) if ended else "",
                               loadavg_start=f"{load0:.2f}",
                               loadavg_end=f"{os.getloadavg()[0]:.2f}",
                               extra_load=args.extra_load,
                               date=dt.datetime.utcnow().strftime("%Y-%m-%dT%H:%M:%SZ"),
                               restart_every=re_every.group(1) if re_every else "0",
                               spec=VARIANTS[variant][0] if variant else "", build=build_id)
                    w.writerow(rec)
                    f.flush()
                    log(f"trial {trial} {name}: exit {j['exit']} {j['target_verdict']} "
                        f"x{j['target_ratio']} {j['target_interval']} ({secs:.0f} s, "
                        f"load {load0:.1f}) {j['other_fails']}")
    finally:
        for p in loads:
            p.kill()


def judged(out: Path, target: str) -> dict[str, str]:
    """A trial's verdict columns from its comparison directory (gate.py --ab as it is now)."""
    code, rows, summary = gate_rows(out)
    ratio, iv, verdict = ratio_of(rows, target) if target else ("", "", "")
    fails = [f"{r[0]} {r[1]}" for r in rows if r[-1] == "FAIL" and f"{r[0]} {r[1]}" != target]
    lvp = ratio_of(rows, "time backend lavapipe")[0] if "time" in target or not target else ""
    return dict(exit=code, summary=summary.split("-> ")[-1], target_ratio=ratio,
                target_interval=iv, target_verdict=verdict, other_fails=";".join(fails),
                lavapipe_ratio=lvp)


def migrate(path: Path, fields: list[str]) -> None:
    """Adds the columns a trials.csv written before them lacks: restart_every 0 (those
    comparisons ran one worker per side for the whole run), lavapipe_ratio empty (rejudge
    fills it in from the kept directories), spec "?" (the variant's SB_GATE_SLOWDOWN was
    not recorded before 2026-12-24; "" is the default build), build empty (the sha256
    of the baseline executable was not recorded before 2026-12-24T07:00Z)."""
    if not path.exists():
        return
    recs = list(csv.DictReader(path.open()))
    if recs and all(f in recs[0] for f in fields):
        return
    for r in recs:
        r.setdefault("restart_every", "0")
        r.setdefault("lavapipe_ratio", "")
        r.setdefault("spec", "?" if r["scenario"] not in ("same", "instr-same") else "")
        r.setdefault("build", "")  # not recorded before 2026-12-24T07:00Z: several builds
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fields)
        w.writeheader()
        w.writerows(recs)


def cmd_rejudge(args) -> None:
    """Every kept trial directory judged again by the current gate.py (the CSV's other
    columns, what was measured, stay)."""
    path = RESULTS / "trials.csv"
    recs = list(csv.DictReader(path.open()))
    for rec in recs:
        rec.setdefault("restart_every", "0")
        out = args.work / f"trial-{rec['scenario']}-{rec['trial']}"
        if (out / "meta.json").exists():
            rec.update(judged(out, rec["target"]))
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, list(recs[0]))
        w.writeheader()
        w.writerows(recs)
    log(f"{path}: {len(recs)} trials judged again")


def false_alarms(rec: dict[str, str]) -> list[str]:
    """The failed checks whose subject does not contain the changed code: for the target
    'time interp soft/phong', the backend soft, soft/phong and soft/phong's cells are
    really slower (true positives); lavapipe or soft/ea failing is a false alarm."""
    fails = [f for f in rec["other_fails"].split(";") if f]
    if not rec["target"]:
        return fails
    subject = rec["target"].rsplit(" ", 1)[1]        # soft/phong, or soft for a backend
    backend = subject.split("/")[0]
    def related(f: str) -> bool:
        s = f.rsplit(" ", 1)[1]
        return s == backend or s == subject or s.startswith(subject + "/")
    return [f for f in fails if not related(f)]


def success(rec: dict[str, str]) -> bool:
    goal, verdict, code = rec["goal"], rec["target_verdict"], int(rec["exit"])
    if goal == "none":
        return code != 1
    if goal == "flag":
        return code == 1 and verdict == "FAIL" and not false_alarms(rec)
    return verdict in ("FAIL", "inconclusive") and code in (1, 3) and not false_alarms(rec)


# scenario -> the goal (GATE.md's table says how far the trials got)
GOALS = {
    "same": "0 regressions in 20 trials",
    "layout": "0 regressions (not the issue's: GATE.md, Code layout)",
    "soft-phong-10": "flagged, naming soft/phong, in >= 19 of 20",
    "lvp-phong-10": "flagged, naming lavapipe/phong, in >= 19 of 20",
    "soft-gouraud-10": "flagged, naming soft/gouraud, in >= 19 of 20",
    "soft-all-10": "flagged in >= 19 of 20",
    "soft-phong-5": "flagged in >= 15 of 20, never passed",
    "lvp-phong-5": "flagged in >= 15 of 20, never passed",
    "instr-same": "never flagged",
    "instr-soft-phong-1": "flagged in 20 of 20",
}


def calibration_table(cal: list[dict[str, str]]) -> str:
    """The latest calibration of each variant at its current spec."""
    lines = ["| variant | SB_GATE_SLOWDOWN | check | measure | rounds | ratio [interval] | load | date |",
             "|---|---|---|---|---|---|---|---|"]
    latest: dict[tuple[str, str, str], dict[str, str]] = {}
    for x in cal:
        if x["variant"] in VARIANTS and x["spec"] == VARIANTS[x["variant"]][0] and x["ratio"]:
            latest[(x["variant"], x["measure"], x["check"])] = x
    for (v, m, c), x in sorted(latest.items()):
        lines.append(f"| {v} | {x['spec']} | {c} | {m} | {x['rounds']} | x{x['ratio']} "
                     f"{x['interval']} | {x['loadavg_start']} | {x['date']} |")
    return "\n".join(lines)


def put_between(text: str, name: str, table: str) -> str:
    a, b = f"<!-- {name} -->", f"<!-- /{name} -->"
    if a not in text or b not in text:
        sys.exit(f"gate_power: {GATE_MD} has no {a} ... {b} markers")
    return text[:text.index(a) + len(a)] + "\n" + table + "\n" + text[text.index(b):]


def cmd_table(args) -> None:
    trials = list(csv.DictReader((RESULTS / "trials.csv").open()))
    cal = list(csv.DictReader((RESULTS / "calibration.csv").open())) \
        if (RESULTS / "calibration.csv").exists() else []
    lines = ["| scenario | workers restarted every | the issue's goal | true slowdown (calibration) "
             "| load average | trials | flagged | inconclusive | passed | false alarms elsewhere "
             "| lavapipe backend ratio (min-max) | goal met | gate run (median, max) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    groups: dict[tuple[str, str, str], list[dict[str, str]]] = {}
    for r in trials:
        key = (r["scenario"], r["extra_load"], r.get("restart_every") or "0", r.get("spec", "?"),
               r.get("build", ""))
        groups.setdefault(key, []).append(r)
    for (name, extra, every, rspec, build), rs in sorted(
            groups.items(), key=lambda kv: (kv[0][4] != "", kv[0][2], kv[0][3] != "?", kv[0][0])):
        variant = SCENARIOS[name][0]
        true = ""
        if variant:
            want = VARIANTS[variant][1]
            spec = VARIANTS[variant][0]
            c = [x for x in cal if want and x["variant"] == variant and x["spec"] == spec
                 and x["check"].split(" ", 1)[1] == want.split(" ", 1)[1]]
            true = "; ".join(f"{x['measure']} x{x['ratio']} {x['interval']}" for x in c) \
                or ("" if want else "none: " + VARIANTS[variant][2])
            if rspec != spec:  # trials of another (or an unrecorded) build of the variant
                true = f"spec {rspec} (not the calibrated {spec})"
        loads = sorted(float(r["loadavg_start"]) for r in rs)
        secs = sorted(float(r["seconds"]) for r in rs)
        flagged = sum(r["target_verdict"] == "FAIL" if r["target"] else int(r["exit"]) == 1
                      for r in rs)
        inconcl = sum((r["target_verdict"] == "inconclusive") if r["target"] else
                      int(r["exit"]) == 3 for r in rs)
        passed = sum((r["target_verdict"] == "pass") if r["target"] else int(r["exit"]) == 0
                     for r in rs)
        others = sum(bool(false_alarms(r)) for r in rs)
        met = sum(success(r) for r in rs)
        load = (f"{loads[0]:.1f}-{loads[-1]:.1f}" + (f" + {extra} busy" if extra != "0" else ""))
        lvp = sorted(float(r["lavapipe_ratio"]) for r in rs if r.get("lavapipe_ratio"))
        lvp_s = f"x{lvp[0]:.3f}-x{lvp[-1]:.3f}" if lvp else "-"
        restarts = "never (one worker per side)" if every == "0" else f"{every} rounds"
        label = name + (f" ({rspec})" if rspec else "") + \
            (f", build {build}" if build else ", earlier builds")
        lines.append(f"| {label} | {restarts} | {GOALS.get(name, '')} | {true or '-'} | {load} | {len(rs)} "
                     f"| {flagged} | {inconcl} | {passed} | {others} | {lvp_s} | {met}/{len(rs)} "
                     f"| {secs[len(secs) // 2]:.0f} s, {secs[-1]:.0f} s |")
    table = "\n".join(lines)
    text = put_between(GATE_MD.read_text(), "gate_power table", table)
    text = put_between(text, "calibration", calibration_table(cal))
    GATE_MD.write_text(text)
    print(table)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("command", choices=["build", "calibrate", "trials", "rejudge", "table"])
    ap.add_argument("--work", type=Path, default=DEFAULT_WORK)
    ap.add_argument("--only", nargs="*", help="variants (build, calibrate) or scenarios (trials; "
                    "in this order, each pass, repeats allowed)")
    ap.add_argument("--rounds", type=int, default=80, help="calibrate: rounds per comparison")
    ap.add_argument("--trials", type=int, default=20)
    ap.add_argument("--extra-load", type=int, default=0, help="trials: busy processes alongside")
    ap.add_argument("--base", type=Path, default=ROOT / "build" / "shadebench",
                    help="the default build: the baseline, and the shadebench that runs compare")
    args = ap.parse_args()
    global BASE
    BASE = args.base.resolve()
    args.work.mkdir(parents=True, exist_ok=True)
    if args.command == "build":
        build(args.work, args.only or list(VARIANTS))
    elif args.command == "calibrate":
        cmd_calibrate(args)
    elif args.command == "trials":
        cmd_trials(args)
    elif args.command == "rejudge":
        cmd_rejudge(args)
    else:
        cmd_table(args)


if __name__ == "__main__":
    main()
