#!/usr/bin/env bash
# The whole test suite, from a fresh machine: setup, the unit and cross-backend tests
# (ctest, also under the Vulkan validation layer), the sanitizer build's tests and a
# bounded fuzz run, the Python report/gate tests, the quick sweep gated against the
# committed baseline (accuracy and missing cells; its times are information, so another
# machine cannot fail it falsely), the A/B performance gate: the pinned commit's build
# against this tree's, interleaved on this machine (GATE.md), and the mutation harness's
# fast subset (every one must be killed). Exits non-zero on the first failing stage.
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

stage "adversarial corpus (tests/hostile: Release under ulimit -v 1 GiB, then ASan + UBSan; 2 s a case)"
python3 tests/hostile/run_corpus.py --shadebench build/shadebench --mode release
python3 tests/hostile/run_corpus.py --shadebench build-asan/shadebench --mode sanitize

# A build that exists only for the gate's own tests: soft phong about x1.4 slower
# (tests/scripts/test_compare*.py; pipelines/soft/gate_slowdown.h). Only the shadebench target.
stage "gate test variant (SB_GATE_SLOWDOWN=SOFT_PHONG=60, shadebench only)"
cmake -S . -B build/gate-variant -G Ninja -DCMAKE_BUILD_TYPE=Release -DSB_TESTS=OFF \
  -DSB_GATE_SLOWDOWN=SOFT_PHONG=60 >/dev/null
cmake --build build/gate-variant -j"$(nproc)" --target shadebench >/dev/null

stage "report and gate tests (pytest; quick sweeps into build/quick-runs, real compare runs)"
PY=$(bash scripts/venv.sh)
SB_SHADEBENCH=build/shadebench SB_QUICK_RUNS_DIR=build/quick-runs \
  SB_GATE_VARIANT=build/gate-variant/shadebench "$PY" -m pytest tests/scripts -q

stage "quick sweep, gated against results/baseline (accuracy, missing cells; times as information)"
"$PY" scripts/gate.py --baseline results/baseline --current build/quick-runs/run0 --no-absolute

# The A/B gate (GATE.md, scripts/gate_ab.sh): the pinned commit's build against this tree's,
# interleaved on this machine. Exit 1 (a regression) fails CI; inconclusive twice warns.
stage "A/B performance gate: the pinned commit against this tree, interleaved (GATE.md)"
bash scripts/gate_ab.sh

stage "mutation testing: the fast subset (scripts/mutate.py --fast; the full run: TESTING.md)"
# Mutates this tree in place (journaled, restored) and rebuilds build/ incrementally; the
# stages above ran the unmutated suite already, so no clean run here.
"$PY" scripts/mutate.py --fast --in-place --no-clean-run --out build/mutations-fast.csv

stage "all passed"
