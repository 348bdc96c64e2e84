"""gate.py's configuration and command line, in-process (issue 18: so that mutmut
attributes them; split from test_gate_checks.py, which holds the checks): load_config's
messages and bounds, main's usage errors, --help and --only-failures, summarize and
print_checks, with the exact lines worked out by hand."""
from __future__ import annotations

from pathlib import Path

import pytest

from conftest import SCRIPTS, run_main

import sys
sys.path.insert(0, str(SCRIPTS))
import gate  # noqa: E402
from gate import FAIL, INFO, NOTE, PASS, SKIP, Check  # noqa: E402

# ------------------------------------------------------------------ load_config

def config_with(tmp_path: Path, old: str, new: str) -> Path:
    text = gate.DEFAULT_CONFIG.read_text()
    for o, n in zip(old.split("||"), new.split("||")):  # "||" joins several edits
        assert o in text, o
        text = text.replace(o, n, 1)
    p = tmp_path / "g.toml"
    p.write_text(text)
    return p


CONFIG_FAULTS = [
    ("rmse           = { rel = 0.05, abs = 2e-6 }", "rmsx = { rel = 0.05, abs = 2e-6 }",
     "accuracy.rmsx is not an errors.csv metric"),
    ("rmse           = { rel = 0.05, abs = 2e-6 }", "rmse = 0.05",
     "accuracy.rmse needs exactly rel and abs"),
    ("rmse           = { rel = 0.05, abs = 2e-6 }", "rmse = { rel = 0.05, abs = 2e-6, x = 1 }",
     "accuracy.rmse needs exactly rel and abs"),
    ('name = "soft ea/phong"\nmin_ms = 0.2\nbackend = "soft"\nnum = "ea"\nden = "phong"',
     'name = "soft ea/phong"', "ratio[0] lacks backend, den, num"),
    ('num = "ea"\nden = "gouraud"', 'den = "gouraud"', "ratio[1] lacks num"),
    ("max_slowdown = 0.5\nalpha = 0.01\n", "", "absolute lacks alpha, max_slowdown"),
    ("max_slowdown = 0.5\n", "", "absolute lacks max_slowdown"),
    ("max_relative_slowdown = 0.8\n", "", "absolute lacks max_relative_slowdown"),
    ("[ab]\n||[ab.instructions]", "[abx]\n||[abx.instructions]", "missing table [ab]"),
    ("alpha = 0.01            #", "alpha = 0.6 #", "ab.alpha must be a number in [1e-09, 0.5], got 0.6"),
    ("alpha = 0.01            #", "alpha = 1e-10 #", "ab.alpha must be a number in [1e-09, 0.5], got 1e-10"),
    ("alpha = 0.01            #", 'alpha = "x" #', "ab.alpha must be a number in [1e-09, 0.5], got 'x'"),
    ("alpha = 0.01            #", "alpha = true #", "ab.alpha must be a number in [1e-09, 0.5], got True"),
    ("alpha = 0.01            #", "#", "ab.alpha must be a number in [1e-09, 0.5], got None"),
    ("threshold = 0.03 ", "threshold = 11 ", "ab.threshold must be a number in [0.0001, 10], got 11"),
    ("threshold = 0.03 ", "threshold = 5e-5 ", "ab.threshold must be a number in [0.0001, 10], got 5e-05"),
    ("cell_threshold = 0.10", "cell_threshold = 11", "ab.cell_threshold must be a number in [0.0001, 10], got 11"),
    ("cell_threshold = 0.10", "cell_threshold = 0", "ab.cell_threshold must be a number in [0.0001, 10], got 0"),
    ("cell_threshold = 0.10", "", "ab.cell_threshold must be a number in [0.0001, 10], got None"),
    ("tight_at_rounds = 16", "tight_at_rounds = 0.5", "ab.tight_at_rounds must be a number in [1, 1e+06], got 0.5"),
    ("tight_at_rounds = 16", "tight_at_rounds = 1000001", "ab.tight_at_rounds must be a number in [1, 1e+06], got 1000001"),
    ("min_rounds = 6 ", "min_rounds = 1 ", "ab.min_rounds must be a number in [2, 1e+06], got 1"),
    ("min_rounds = 6 ", "min_rounds = 1000001 ", "ab.min_rounds must be a number in [2, 1e+06], got 1000001"),
    ("winsorize_k = 3 ", "winsorize_k = 0.4 ", "ab.winsorize_k must be a number in [0.5, 1e+09], got 0.4"),
    ("winsorize_k = 3 ", "winsorize_k = 2e9 ", "ab.winsorize_k must be a number in [0.5, 1e+09], got 2000000000.0"),
    ("threshold = 0.005 ", "threshold = 1 ", "ab.instructions.threshold must be a number in (0, 1)"),
    ("threshold = 0.005 ", "threshold = 0 ", "ab.instructions.threshold must be a number in (0, 1)"),
    ("threshold = 0.005 ", 'threshold = "a" ', "ab.instructions.threshold must be a number in (0, 1)"),
    ("[ab.instructions]\nthreshold = 0.005 ", "[ab.instructionz]\nthreshold = 0.005 ",
     "ab.instructions.threshold must be a number in (0, 1)"),
]


@pytest.mark.parametrize("old, new, message", CONFIG_FAULTS, ids=[f[2][:40] for f in CONFIG_FAULTS])
def test_load_config_names_the_file_and_the_fault(tmp_path, old, new, message):
    p = config_with(tmp_path, old, new)
    with pytest.raises(gate.BadInput) as e:
        gate.load_config(p)
    assert str(e.value) == f"{p}: {message}"


def test_load_config_accepts_the_bounds_and_a_disabled_absolute(tmp_path):
    p = config_with(tmp_path, "max_slowdown = 0.5\nalpha = 0.01\n", "")
    p.write_text(p.read_text().replace("enabled = true", "enabled = false"))
    cfg = gate.load_config(p)
    assert cfg["absolute"]["enabled"] is False
    for old, new in (("alpha = 0.01            #", "alpha = 0.5 #"),
                     ("alpha = 0.01            #", "alpha = 1e-9 #"),
                     ("threshold = 0.03 ", "threshold = 10 "),
                     ("threshold = 0.03 ", "threshold = 1e-4 "),
                     ("tight_at_rounds = 16", "tight_at_rounds = 1"),
                     ("min_rounds = 6 ", "min_rounds = 2 "),
                     ("min_rounds = 6 ", "min_rounds = 1000000 "),
                     ("winsorize_k = 3 ", "winsorize_k = 0.5 "),
                     ("winsorize_k = 3 ", "winsorize_k = 1e9 "),
                     ("threshold = 0.005 ", "threshold = 0.999 ")):
        assert gate.load_config(config_with(tmp_path, old, new))["ab"]


def test_load_config_malformed_toml(tmp_path):
    p = tmp_path / "g.toml"
    p.write_text("[ab\n")
    with pytest.raises(gate.BadInput, match=r"^.*g\.toml: malformed TOML \(.+\)$"):
        gate.load_config(p)


# ------------------------------------------------------------------ main, summarize, print

def test_main_usage_errors_exit_2_with_argparse_message(run_copy):
    a = run_copy("a")
    for argv, msg in ((["--ab", a, "--baseline", a], "--ab takes no --baseline, --current or --no-absolute"),
                      (["--ab", a, "--current", a], "--ab takes no"),
                      (["--ab", a, "--no-absolute"], "--ab takes no"),
                      (["--baseline", a], "give --ab DIR, or --baseline DIR_A and --current DIR_B"),
                      (["--current", a], "give --ab DIR"),
                      ([], "give --ab DIR")):
        r = run_main("gate", *argv)
        assert r.returncode == 2 and msg in r.stderr, (argv, r.stderr)
        assert r.stdout == ""


def test_main_config_of_the_wrong_shape_exits_2_naming_it(run_copy, tmp_path):
    a = run_copy("a")
    cfg = config_with(tmp_path, "max_slowdown = 0.5", 'max_slowdown = "far"')
    r = run_main("gate", "--baseline", a, "--current", a, "--config", cfg)
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr == (f"gate: bad input: {cfg}: ValueError: could not convert string to "
                        "float: 'far'\n")


def test_main_only_failures_prints_the_failing_rows(run_copy):
    from conftest import edit_csv
    a, b = run_copy("a"), run_copy("b")
    edit_csv(b / "errors.csv", lambda df: df.assign(rmse=df["rmse"].where(df.index != 1, "0.0088")))
    r = run_main("gate", "--baseline", a, "--current", b, "--only-failures", "--no-absolute")
    assert r.returncode == 1
    lines = r.stdout.splitlines()
    assert len(lines) == 3, lines  # the head, the row, the summary
    assert lines[0].split() == ["check", "subject", "value", "limit", "verdict"]
    assert lines[1].split() == ["accuracy", "rmse", "soft/phong/sphere/L1/64x64/t2/ref=exact",
                                "0.0088", ">=", "0.00418,", "<=", "0.00462", "FAIL"]
    assert lines[2].startswith("gate: ") and lines[2].endswith("-> REGRESSION")


def test_print_checks_aligns_columns():
    import io
    out = io.StringIO()
    gate.print_checks([Check("a", "bb", "c", "dddddd", PASS), Check("eeeeee", "f", "ggg", "h", FAIL)],
                      False, out)
    assert out.getvalue() == ("check   subject  value  limit   verdict\n"
                              "a       bb       c      dddddd  pass\n"
                              "eeeeee  f        ggg    h       FAIL\n")
    out = io.StringIO()
    gate.print_checks([Check("a", "b", "c", "d", PASS), Check("e", "f", "g", "h", FAIL)], True, out)
    assert out.getvalue() == "check  subject  value  limit  verdict\ne      f        g      h      FAIL\n"


def checks_of(*verdicts_and_names) -> list[Check]:
    return [Check(name, "s", "v", "l", v) for v, name in verdicts_and_names]


def test_summarize_committed_mode_counts_each_verdict():
    cs = checks_of((PASS, "a"), (PASS, "a"), (NOTE, "n"), (SKIP, "s"), (INFO, "i"), (INFO, "i"),
                   (INFO, "i"))
    assert gate.summarize(cs, False) == (
        "gate: 7 rows: 2 pass, 0 FAIL, 1 note, 1 skip, 3 info (not judged) -> PASS", 0)
    assert gate.summarize(cs + checks_of((FAIL, "f")), False) == (
        "gate: 8 rows: 2 pass, 1 FAIL, 1 note, 1 skip, 3 info (not judged) -> REGRESSION", 1)
    # Inconclusive only means something in the A/B mode.
    assert gate.summarize(checks_of((gate.INCONCLUSIVE, "time interp")), False)[1] == 0


def test_summarize_ab_mode_inconclusive_and_not_compared():
    cs = checks_of((PASS, "time backend"), (gate.INCONCLUSIVE, "time cell"),
                   (gate.IMPROVEMENT, "time interp"))
    assert gate.summarize(cs, True) == (
        "gate: 3 rows: 1 pass, 0 FAIL, 1 inconclusive (0 of interpolants or backends), "
        "1 improvement, 0 note, 0 skip, 0 info (not judged) -> PASS", 0)
    cs += checks_of((gate.INCONCLUSIVE, "time interp"), (gate.NOT_COMPARED, "new cell"))
    assert gate.summarize(cs, True) == (
        "gate: 5 rows: 1 pass, 0 FAIL, 2 inconclusive (1 of interpolants or backends), "
        "1 improvement, 0 note, 0 skip, 0 info (not judged), 1 not compared (new to the "
        "candidate: move the pin to judge them) -> INCONCLUSIVE", 3)
    assert gate.summarize(cs + checks_of((FAIL, "time cell")), True)[1] == 1


# ------------------------------------------------------------------ from mutmut's survivors

def test_main_with_a_config_of_only_the_ab_tables(run_copy, tmp_path):
    """No [accuracy], no [[ratio]]: the committed-baseline mode judges cells only (the
    fixture's three failed rows are notes: failed in the baseline too)."""
    cfg = tmp_path / "min.toml"
    cfg.write_text("[ab]\nalpha = 0.01\nthreshold = 0.03\ncell_threshold = 0.1\ntight_at_rounds = 16\nmin_rounds = 6\n"
                   "winsorize_k = 3\n[ab.instructions]\nthreshold = 0.005\n[absolute]\n"
                   "enabled = false\n")
    a = run_copy("a")
    r = run_main("gate", "--baseline", a, "--current", a, "--config", cfg)
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines()[-1] == ("gate: 4 rows: 0 pass, 0 FAIL, 3 note, 1 skip, 0 info "
                                         "(not judged) -> PASS")


def test_main_help_names_the_modes_and_options():
    r = run_main("gate", "--help")
    assert r.returncode == 0
    text = " ".join(r.stdout.split())
    for part in ("The CI performance and accuracy gate (issues 7 and 11). Two modes:",
                 "--ab DIR judge a `shadebench compare` directory (the A/B mode)",
                 "--baseline BASELINE the reference run's DIR",
                 "--current CURRENT the run to judge",
                 "--config CONFIG thresholds (default gate.toml beside this script)",
                 "--no-absolute skip absolute time checks even on the same machine",
                 "--only-failures print only FAIL rows"):
        assert part in text, part
