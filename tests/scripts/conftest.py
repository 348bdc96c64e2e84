"""Shared helpers for the report and gate tests: a writable copy of the committed fixture
run, CSV edits that keep every other byte as the harness wrote it, and script runners."""
from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path
from typing import Callable

import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPTS = ROOT / "scripts"
FIXTURE = Path(__file__).resolve().with_name("fixture")


def run_script(name: str, *args: str | Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(SCRIPTS / name), *map(str, args)],
                          capture_output=True, text=True, timeout=300)


def read_csv(path: Path) -> pd.DataFrame:
    return pd.read_csv(path, dtype=str, keep_default_na=False)


def write_csv(df: pd.DataFrame, path: Path) -> None:
    df.to_csv(path, index=False, lineterminator="\n")


def edit_csv(path: Path, change: Callable[[pd.DataFrame], pd.DataFrame]) -> None:
    write_csv(change(read_csv(path)), path)


def cell_mask(df: pd.DataFrame, **match: str) -> pd.Series:
    mask = pd.Series(True, index=df.index)
    for col, value in match.items():
        mask &= df[col] == str(value)
    return mask


@pytest.fixture
def run_copy(tmp_path: Path) -> Callable[[str], Path]:
    """run_copy(name) -> a fresh copy of the fixture run in tmp_path/name."""
    def make(name: str) -> Path:
        dest = tmp_path / name
        shutil.copytree(FIXTURE, dest, ignore=shutil.ignore_patterns("report"))
        return dest
    return make
