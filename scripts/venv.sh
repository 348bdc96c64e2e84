#!/usr/bin/env bash
# Make (or reuse) the repo's Python venv for scripts/ and print its python's path.
#
#   PY=$(bash scripts/venv.sh)       # then: "$PY" scripts/report.py DIR
#
# Idempotent: the venv lives in .venv/ at the repo root, and pip runs only when
# scripts/requirements.txt changed since the last successful install (a sha256 stamp
# in .venv/). Everything but the final path goes to stderr. PYTHON picks the
# interpreter that creates the venv (default python3; the pins are for 3.11).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$root/.venv"
req="$root/scripts/requirements.txt"
stamp="$venv/.requirements.sha256"
python="${PYTHON:-python3}"

if [[ ! -x "$venv/bin/python" ]] || ! "$venv/bin/python" -c 'import sys' 2>/dev/null; then
    echo "venv.sh: creating $venv with $("$python" --version 2>&1)" >&2
    rm -rf "$venv"
    "$python" -m venv "$venv" >&2
fi

want="$(sha256sum "$req" | cut -d' ' -f1)"
have="$(cat "$stamp" 2>/dev/null || true)"
if [[ "$want" != "$have" ]]; then
    echo "venv.sh: installing $req" >&2
    "$venv/bin/python" -m pip install --disable-pip-version-check -q -r "$req" >&2
    echo "$want" > "$stamp"
fi

echo "$venv/bin/python"
