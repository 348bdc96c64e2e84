#!/usr/bin/env bash
# The whole test suite, from a fresh machine: setup, the unit and cross-backend tests
# (ctest, also under the Vulkan validation layer), the sanitizer build's tests and a
# bounded fuzz run, the Python report/gate tests, and the quick sweep gated against the
# committed baseline (accuracy and within-run ratios only, so another machine cannot
# fail it falsely). Exits non-zero on the first failing stage.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
export VK_DRIVER_FILES="${VK_DRIVER_FILES:-/usr/share/vulkan/icd.d/lvp_icd.x86_64.json}"
start=$(date +%s)
stage() { echo; echo "=== $* ($(( $(date +%s) - start )) s)"; }

stage "setup"
bash scripts/setup.sh

stage "unit, cross-backend and hard-case tests (Release)"
ctest --test-dir build --output-on-failure -j2

stage "sanitizer build (ASan + UBSan, clang) and its tests"
CC=clang CXX=clang++ cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSB_SANITIZE=ON -DSB_FUZZ=ON >/dev/null
cmake --build build-asan -j"$(nproc)"
# lavapipe's LLVM JIT is not instrumented and trips LeakSanitizer on its own allocations;
# the Vulkan tests run in the Release build (with and without the validation layer).
ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j2 -LE vulkan

stage "report and gate tests (pytest; runs the quick sweep 4 times into build/quick-runs)"
PY=$(bash scripts/venv.sh)
SB_SHADEBENCH=build/shadebench SB_QUICK_RUNS_DIR=build/quick-runs "$PY" -m pytest tests/scripts -q

stage "quick sweep, gated against results/baseline (accuracy and within-run ratios)"
"$PY" scripts/gate.py --baseline results/baseline --current build/quick-runs/run0 --no-absolute

stage "all passed"
