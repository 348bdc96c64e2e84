"""gate.py and report.py over a corpus of damaged run folders (issue 16): both read a run
through sweep_tables.py and must reject every damaged table the same way, with exit 2 and
one line naming the file and the fault, never a traceback. A damaged image is a note in
the report (as a missing one is), a damaged meta.json a warning there (the gate needs it).

Each damage runs against three readers: the gate with the damaged run as baseline, the
gate with it as current, and the report. They are called in-process (an exception escaping
main() fails the test as a traceback would); a few run as real processes too."""
from __future__ import annotations

import contextlib
import io
import os
import sys
from pathlib import Path
from typing import Callable

import pandas as pd
import pytest

from conftest import SCRIPTS, edit_csv, read_csv, run_script, write_csv

sys.path.insert(0, str(SCRIPTS))
import gate  # noqa: E402
import report  # noqa: E402


def set_cell(table: str, col: str, value: str, row: int = 0) -> Callable[[Path], None]:
    def damage(d: Path) -> None:
        df = read_csv(d / table)
        df.at[row, col] = value
        write_csv(df, d / table)
    return damage


def rewrite(table: str, fn: Callable[[bytes], bytes]) -> Callable[[Path], None]:
    def damage(d: Path) -> None:
        (d / table).write_bytes(fn((d / table).read_bytes()))
    return damage


def drop_field(table: str, line: int) -> Callable[[Path], None]:
    def fn(data: bytes) -> bytes:
        lines = data.split(b"\n")
        lines[line] = lines[line].rsplit(b",", 1)[0]
        return b"\n".join(lines)
    return rewrite(table, fn)


def replace_with_folder(name: str) -> Callable[[Path], None]:
    def damage(d: Path) -> None:
        (d / name).unlink()
        (d / name).mkdir()
    return damage


def duplicate_row(table: str, row: int = 0) -> Callable[[Path], None]:
    return lambda d: edit_csv(d / table, lambda df: pd.concat([df, df.iloc[[row]]]))


# name -> (damage, fault fragment, the file the message must name). Every one is exit 2.
TABLE_DAMAGES: dict[str, tuple[Callable[[Path], None], str, str]] = {
    "summary torn mid-row": (rewrite("summary.csv", lambda b: b[:-20]), "is torn", "summary.csv"),
    "errors torn mid-row": (rewrite("errors.csv", lambda b: b[:-7]), "is torn", "errors.csv"),
    "timings torn mid-row": (rewrite("timings.csv", lambda b: b[:-3]), "is torn", "timings.csv"),
    "summary missing field": (drop_field("summary.csv", 3), "line 4: 17 fields, the header has 18", "summary.csv"),
    "errors missing field": (drop_field("errors.csv", 2), "line 3: 23 fields, the header has 24", "errors.csv"),
    "summary extra field": (rewrite("summary.csv", lambda b: b.replace(b",\n", b",,x\n", 1)), "fields, the header has",
                            "summary.csv"),
    "unterminated quote": (rewrite("errors.csv", lambda b: b.replace(b"\n1,", b'\n1,"', 1)), "malformed CSV",
                           "errors.csv"),
    "rmse -1": (set_cell("errors.csv", "rmse", "-1"), "line 2: rmse -1 is out of range [0, inf]", "errors.csv"),
    "rmse inf": (set_cell("errors.csv", "rmse", "inf"), "rmse inf is not finite", "errors.csv"),
    "rmse nan": (set_cell("errors.csv", "rmse", "nan"), "rmse is empty but error is empty too", "errors.csv"),
    "rmse above max_abs": (set_cell("errors.csv", "rmse", "0.5"), "rmse 0.5 exceeds max_abs", "errors.csv"),
    "max_abs negative": (set_cell("errors.csv", "max_abs", "-0.1"), "max_abs -0.1 is out of range", "errors.csv"),
    "angle 200": (set_cell("errors.csv", "max_angle_deg", "200", row=1), "max_angle_deg 200 is out of range [0, 180]",
                  "errors.csv"),
    "over_1lsb 150": (set_cell("errors.csv", "over_1lsb_pct", "150"), "over_1lsb_pct 150 is out of range [0, 100]",
                      "errors.csv"),
    "covered_px fraction": (set_cell("errors.csv", "covered_px", "20.5"), "covered_px 20.5 is not an integer",
                            "errors.csv"),
    "covered_px negative": (set_cell("errors.csv", "covered_px", "-3"), "covered_px -3 is out of range", "errors.csv"),
    "psnr -inf": (set_cell("errors.csv", "psnr_db", "-inf"), "psnr_db -inf is not finite", "errors.csv"),
    "ms_median zero": (set_cell("summary.csv", "ms_median", "0"), "ms_median 0 is out of range (0, inf]", "summary.csv"),
    "ms_median negative": (set_cell("summary.csv", "ms_median", "-2"), "ms_median -2 is out of range", "summary.csv"),
    "ms_median words": (set_cell("summary.csv", "ms_median", "fast"), "ms_median 'fast' is not a number", "summary.csv"),
    "ms_median empty": (set_cell("summary.csv", "ms_median", ""), "ms_median is empty but error is empty too",
                        "summary.csv"),
    "ms_min above median": (set_cell("summary.csv", "ms_min", "2.5"), "ms_min 2.5 exceeds ms_median 2", "summary.csv"),
    "ms_p90 below median": (set_cell("summary.csv", "ms_p90", "1.99"), "ms_median 2 exceeds ms_p90 1.99", "summary.csv"),
    "spread below 1": (set_cell("summary.csv", "spread_p90_min", "0.5"), "spread_p90_min 0.5 is out of range",
                       "summary.csv"),
    "frames negative": (set_cell("summary.csv", "frames", "-5"), "frames -5 is out of range", "summary.csv"),
    "triangles fraction": (set_cell("summary.csv", "triangles", "80.5"), "triangles 80.5 is not an integer",
                           "summary.csv"),
    "timings ms zero": (set_cell("timings.csv", "ms", "0", row=1), "line 3: ms 0 is out of range (0, inf]",
                        "timings.csv"),
    "timings warmup 2": (set_cell("timings.csv", "warmup", "2", row=1), "warmup 2 is out of range [0, 1]", "timings.csv"),
    "timings frame negative": (set_cell("timings.csv", "frame", "-1", row=1), "frame -1 is out of range",
                               "timings.csv"),
    "gpu_ms negative": (set_cell("timings.csv", "gpu_ms", "-1", row=1), "gpu_ms -1 is out of range", "timings.csv"),
    "width zero": (set_cell("summary.csv", "width", "0"), "width 0 is below 1", "summary.csv"),
    "threads words": (set_cell("errors.csv", "threads", "two"), "threads 'two' is not an integer", "errors.csv"),
    "mesh_level words": (set_cell("timings.csv", "mesh_level", "L1"), "mesh_level 'L1' is not an integer", "timings.csv"),
    "schema version 2": (set_cell("summary.csv", "schema_version", "2", row=4), "line 6: schema_version '2'",
                         "summary.csv"),
    "missing column": (lambda d: edit_csv(d / "summary.csv", lambda df: df.drop(columns="ms_min")),
                       "missing columns: ms_min", "summary.csv"),
    "column twice": (rewrite("errors.csv", lambda b: b.replace(b",rmse,", b",rmse,rmse,", 1)
                             .replace(b"\n1,", b"\n1,", 1)), "malformed CSV", "errors.csv"),
    "duplicated summary row": (duplicate_row("summary.csv"), "duplicate row for soft/gouraud/sphere/L1", "summary.csv"),
    "duplicated errors row": (duplicate_row("errors.csv", 3), "errors.csv: line", "errors.csv"),
    "duplicated timings row": (duplicate_row("timings.csv", 2), "timings.csv: line", "timings.csv"),
    "binary table": (rewrite("summary.csv", lambda b: bytes(range(256)) * 4), "not UTF-8 text", "summary.csv"),
    "nul in table": (rewrite("errors.csv", lambda b: b.replace(b"exact", b"ex\0ct", 1)), "NUL byte", "errors.csv"),
    "empty table": (rewrite("timings.csv", lambda b: b""), "empty (no header)", "timings.csv"),
    "table is a folder": (replace_with_folder("errors.csv"), "not a regular file", "errors.csv"),
    "table missing": (lambda d: (d / "timings.csv").unlink(), "timings.csv: missing", "timings.csv"),
}

# Damage to what only one reader needs: (damage, gate exit, report exit, fragment, file);
# report exit None: not run through the report (each such report is a full page, ~8 s).
OTHER_DAMAGES: dict[str, tuple[Callable[[Path], None], int, int | None, str, str]] = {
    "meta garbage": (lambda d: (d / "meta.json").write_text("{not json"), 2, 0, "malformed JSON", "meta.json"),
    "meta binary": (lambda d: (d / "meta.json").write_bytes(b"\xff\xfe\x00\x01"), 2, None, "not UTF-8", "meta.json"),
    "meta folder": (replace_with_folder("meta.json"), 2, None, "not a regular file", "meta.json"),
    "meta missing": (lambda d: (d / "meta.json").unlink(), 2, None, "missing", "meta.json"),
    "png truncated": (lambda d: trunc(d / "images/soft_ea_sphere_L2_64x64.png"), 0, 0, "unreadable PNG",
                      "soft_ea_sphere_L2_64x64.png"),
    "npy truncated": (lambda d: trunc(d / "images/soft_ea_sphere_L2_64x64.npy"), 0, 0, "truncated",
                      "soft_ea_sphere_L2_64x64.npy"),
    "reference npy garbage": (lambda d: (d / "images/ref_exact_sphere_L2_64x64.npy").write_bytes(b"garbage"), 0, 0,
                              "not an NPY file", "ref_exact_sphere_L2_64x64.npy"),
    "image is a folder": (lambda d: folder(d / "images/soft_phong_sphere_L2_64x64.png"), 0, 0, "not a regular file",
                          "soft_phong_sphere_L2_64x64.png"),
    "stability garbage": (lambda d: (d / "stability.csv").write_bytes(b"\x00\x01garbage"), 0, 2, "stability.csv",
                          "stability.csv"),
    "stability torn": (rewrite("stability.csv", lambda b: b[:-5]), 0, 2, "is torn", "stability.csv"),
}


def trunc(p: Path) -> None:
    p.write_bytes(p.read_bytes()[: len(p.read_bytes()) // 2])


def folder(p: Path) -> None:
    p.unlink()
    p.mkdir()


def call(module, argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = module.main(argv)
    return rc, out.getvalue(), err.getvalue()


def readers(good: Path, bad: Path, tmp: Path) -> dict[str, tuple]:
    return {
        "gate-baseline": (gate, ["--baseline", str(bad), "--current", str(good), "--no-absolute"]),
        "gate-current": (gate, ["--baseline", str(good), "--current", str(bad), "--no-absolute"]),
        "report": (report, [str(bad), "--out", str(tmp / "report-out")]),
    }


def check_one_line(rc: int, err: str, want_rc: int, fragment: str, named: str) -> None:
    assert rc == want_rc, err
    assert "Traceback" not in err
    if want_rc == 2:
        lines = err.strip().splitlines()
        assert len(lines) == 1, err
        assert ": bad input: " in lines[0], lines[0]
        assert named in lines[0] and fragment in lines[0], lines[0]


@pytest.mark.parametrize("reader", ["gate-baseline", "gate-current", "report"])
@pytest.mark.parametrize("fault", sorted(TABLE_DAMAGES))
def test_damaged_table_exits_2_naming_the_file(run_copy, tmp_path, fault, reader):
    good, bad = run_copy("good"), run_copy("bad")
    damage, fragment, named = TABLE_DAMAGES[fault]
    damage(bad)
    module, argv = readers(good, bad, tmp_path)[reader]
    rc, _, err = call(module, argv)
    check_one_line(rc, err, 2, fragment, str(bad / named))


def other_damage_cases() -> list[tuple[str, str]]:
    """(fault, reader) pairs; a report exit of None leaves that fault to the gate."""
    readers_all = ["gate-baseline", "gate-current", "report"]
    return [(f, r) for f in sorted(OTHER_DAMAGES) for r in readers_all
            if (OTHER_DAMAGES[f][2] if r == "report" else OTHER_DAMAGES[f][1]) is not None]


@pytest.mark.parametrize(("fault", "reader"), other_damage_cases())
def test_damaged_meta_images_and_stability(run_copy, tmp_path, fault, reader):
    good, bad = run_copy("good"), run_copy("bad")
    damage, gate_rc, report_rc, fragment, named = OTHER_DAMAGES[fault]
    want = report_rc if reader == "report" else gate_rc
    damage(bad)
    module, argv = readers(good, bad, tmp_path)[reader]
    rc, out, err = call(module, argv)
    if want == 0 and reader != "report":
        assert rc in (0, 1) and "Traceback" not in err, err  # the gate does not read images
        return
    check_one_line(rc, err, want, fragment, named)
    if want == 0:  # the report goes on and says what it left out
        said = out + err
        assert named in said and fragment in said, said


def test_report_into_a_folder_it_cannot_write(run_copy, tmp_path):
    run = run_copy("r")
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    rc, _, err = call(report, [str(run), "--out", str(blocker / "report")])
    check_one_line(rc, err, 2, "cannot write the report there", str(blocker / "report"))
    if os.geteuid() != 0:  # root writes into a read-only folder anyway
        ro = tmp_path / "ro"
        ro.mkdir(mode=0o555)
        rc, _, err = call(report, [str(run), "--out", str(ro / "report")])
        check_one_line(rc, err, 2, "cannot write the report there", str(ro / "report"))


CONFIG_DAMAGES = {
    "binary": (b"\xff\xfe\x00garbage\x80", "not UTF-8 text"),
    "nul": (b"[accuracy]\n\0\n", "NUL byte"),
    "toml syntax": (b"[accuracy\n", "malformed TOML"),
    "wrong shape": (b"accuracy = 3\n", "AttributeError"),
    "ratio not a table": (b"ratio = [1, 2]\n", "TypeError"),
}


@pytest.mark.parametrize("fault", sorted(CONFIG_DAMAGES))
def test_gate_bad_config_exits_2(run_copy, tmp_path, fault):
    data, fragment = CONFIG_DAMAGES[fault]
    cfg = tmp_path / "gate.toml"
    cfg.write_bytes(data)
    a, b = run_copy("a"), run_copy("b")
    rc, _, err = call(gate, ["--baseline", str(a), "--current", str(b), "--config", str(cfg)])
    check_one_line(rc, err, 2, fragment, str(cfg))


def test_gate_config_is_a_folder(run_copy, tmp_path):
    rc, _, err = call(gate, ["--baseline", str(run_copy("a")), "--current", str(run_copy("b")),
                             "--config", str(tmp_path)])
    check_one_line(rc, err, 2, "not a regular file", str(tmp_path))


@pytest.mark.parametrize("script", ["gate.py", "report.py"])
def test_as_processes_one_line_no_traceback(run_copy, tmp_path, script):
    """The same through a real interpreter: a torn summary.csv and a binary --config."""
    good, bad = run_copy("good"), run_copy("bad")
    rewrite("summary.csv", lambda b: b[:-20])(bad)
    args = (["--baseline", good, "--current", bad] if script == "gate.py" else [bad, "--out", tmp_path / "o"])
    r = run_script(script, *args)
    check_one_line(r.returncode, r.stderr, 2, "is torn", str(bad / "summary.csv"))
    if script == "gate.py":
        cfg = tmp_path / "bin.toml"
        cfg.write_bytes(bytes(range(256)))
        r = run_script("gate.py", "--baseline", good, "--current", good, "--config", cfg)
        check_one_line(r.returncode, r.stderr, 2, "not UTF-8 text", str(cfg))
