#!/usr/bin/env bash
# The main job: setup, the default sweep (bench/sweeps/default.toml, lavapipe and the C
# path) into results/runs/DATE, and its report (results/runs/DATE/report/index.html).
# Pass --resume DIR to continue an interrupted run.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
export VK_DRIVER_FILES="${VK_DRIVER_FILES:-/usr/share/vulkan/icd.d/lvp_icd.x86_64.json}"
bash scripts/setup.sh
if [[ "${1:-}" == "--resume" && -n "${2:-}" ]]; then
  out="$2"
  ./build/shadebench sweep --config bench/sweeps/default.toml --out "$out" --resume
else
  out="results/runs/$(date +%Y%m%d-%H%M%S)"
  ./build/shadebench sweep --config bench/sweeps/default.toml --out "$out"
fi
./build/shadebench stability --out "$out"
PY=$(bash scripts/venv.sh)
"$PY" scripts/report.py "$out"
echo "report: $out/report/index.html"
