"""What the `shadebench compare` tests share (test_compare.py, test_compare_runs.py,
test_compare_stats.py; issue 11): the two builds, a config writer, the compare and
gate.py --ab runs, the parsers of gate's table, and the module fixtures.

The builds: SB_SHADEBENCH (default build/shadebench) and SB_GATE_VARIANT (default
build/gate-variant/shadebench), the project built with -DSB_GATE_SLOWDOWN=SOFT_PHONG=60:
an extra loop in the soft phong span kernel that makes soft phong about x1.4 slower over the
cells of the config below, the case the committed-baseline gate could not see (issue 11).
The loop's cost is fixed per 8 pixels, so each speed-up of phong itself makes it weigh
more: 110 iterations gave x1.50 on 2026-12-15 and x1.82-x2.11 after the integer power and
phong's per-triangle constants (2026-12-24), when a 2-round estimate above x2 failed
test_two_rounds_are_inconclusive_with_their_mde in CI; 50 gave x1.35 and 60 x1.43, x1.46 in
16-round runs (2026-12-24, 14:10). scripts/test.sh builds both.
"""
from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT, SCRIPTS, run_script

sys.path.insert(0, str(SCRIPTS))
import gate  # noqa: E402

SHADEBENCH = Path(os.environ.get("SB_SHADEBENCH", ROOT / "build" / "shadebench")).resolve()
VARIANT = Path(os.environ.get("SB_GATE_VARIANT",
                              ROOT / "build" / "gate-variant" / "shadebench")).resolve()
SCENES = ROOT / "meshes" / "scenes"
ENV = dict(os.environ, VK_DRIVER_FILES=os.environ.get(
    "VK_DRIVER_FILES", "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json"))


def need(path: Path) -> Path:
    assert path.is_file(), (f"{path}: missing; scripts/test.sh builds it (the variant: cmake -S . "
                            "-B build/gate-variant -DSB_GATE_SLOWDOWN=SOFT_PHONG=60 -DSB_TESTS=OFF "
                            "&& cmake --build build/gate-variant --target shadebench)")
    return path


def write_config(path: Path, backends=("soft",), interps=("gouraud", "phong", "ea"),
                 scenes=(("sphere", [2, 4]), ("torus", [3])), res=((256, 256),),
                 frames: int = 5, warmup: int = 1) -> Path:
    lines = [f"backends = {json.dumps(list(backends))}", f"interps = {json.dumps(list(interps))}",
             f"resolutions = {json.dumps([list(r) for r in res])}", f"frames = {frames}",
             f"warmup = {warmup}", "threads = [1]"]
    for name, levels in scenes:
        lines += ["[[scenes]]", f'file = "{SCENES / (name + ".toml")}"']
        if levels:
            lines.append(f"levels = {json.dumps(levels)}")
    path.write_text("\n".join(lines) + "\n")
    return path


def compare(out: Path, config: Path, baseline: Path, candidate: Path | None = None,
            *extra: str, timeout: float = 600) -> subprocess.CompletedProcess:
    cmd = [str(need(SHADEBENCH)), "compare", "--config", str(config), "--out", str(out),
           "--baseline", str(baseline)]
    if candidate is not None:
        cmd += ["--candidate", str(candidate)]
    return subprocess.run(cmd + list(extra), capture_output=True, text=True, env=ENV,
                          timeout=timeout)


def gate_ab(out: Path) -> subprocess.CompletedProcess:
    return run_script("gate.py", "--ab", out)


def rows(stdout: str) -> list[list[str]]:
    return [re.split(r"\s{2,}", l.strip()) for l in stdout.strip().splitlines()[1:-1]]


def verdicts(stdout: str, check: str) -> dict[str, str]:
    """subject -> verdict of every row of `check` ('time interp', 'time cell', ...)."""
    return {r[1]: r[-1] for r in rows(stdout) if r[0] == check}


@pytest.fixture(scope="module")
def soft_config(tmp_path_factory) -> Path:
    return write_config(tmp_path_factory.mktemp("cfg") / "soft.toml")


# Runs that must reach a verdict use the adaptive rounds (--budget-s): undecided cells run
# again until decided. At a fixed 12 rounds, a CI machine's load once left two of the three
# soft phong cells, and the whole improvement run, inconclusive (2026-12-15); the
# confidence sequences are always valid, so running on until decided keeps their error
# rates, and a busy machine costs time instead of a false verdict.
DECIDE = ("--rounds", "400", "--budget-s", "120")


@pytest.fixture(scope="module")
def regression(tmp_path_factory, soft_config) -> tuple[Path, subprocess.CompletedProcess]:
    """The default build as baseline, the x1.4-soft-phong variant as candidate."""
    out = tmp_path_factory.mktemp("ab") / "regression"
    r = compare(out, soft_config, SHADEBENCH, need(VARIANT), *DECIDE)
    assert r.returncode == 0, r.stderr
    return out, gate_ab(out)

