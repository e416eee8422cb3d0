#!/usr/bin/env bash
# Quick start, command 2: set up (if needed), build the C++ library, tests and benchmarks, and run every test:
# GoogleTest under ctest, then pytest. Exits non-zero if anything fails.
set -euo pipefail
LOADERSIM_EXTRAS="[test]"
LOADERSIM_DEBS="libgtest-dev libbenchmark-dev libtomlplusplus-dev"
source "$(dirname "${BASH_SOURCE[0]}")/bootstrap.sh"

BUILD="$ROOT/build/cpp"
log "configuring and building the C++ tree in $BUILD"
cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPython_EXECUTABLE="$PY" \
  -DLOADERSIM_BUILD_TESTS=ON -DLOADERSIM_BUILD_BENCH=ON -DLOADERSIM_WARNINGS_AS_ERRORS=ON >/dev/null
cmake --build "$BUILD" -j "$(nproc)"

log "C++ tests (ctest)"
ctest --test-dir "$BUILD" --output-on-failure -j "$(nproc)"

log "Python lint (ruff)"
cd "$ROOT"
"$VENV/bin/ruff" check python tests/python

log "size limits (functions ≤ 120 lines, files ≤ 800, in cpp/ and python/)"
"$PY" scripts/check_limits.py

log "Python tests (pytest)"
LOADERSIM_REQUIRE_BUILT=1 "$PY" -m pytest -q tests/python   # a program the build should have made fails, not skips
