#!/usr/bin/env bash
# Quick start, command 2: set up (if needed), build the C++ library, tests and benchmarks, and run every test:
# GoogleTest under ctest, then pytest; then the GoogleTest suite again under AddressSanitizer and
# UndefinedBehaviorSanitizer, and each libFuzzer target for 30 s (docs/fuzzing.md). Exits non-zero if anything
# fails.
set -euo pipefail
LOADERSIM_EXTRAS="[test]"
LOADERSIM_DEBS="libgtest-dev libbenchmark-dev libtomlplusplus-dev clang-14 libclang-rt-14-dev"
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

ASAN="$ROOT/build/asan"
log "C++ tests again under AddressSanitizer and UndefinedBehaviorSanitizer in $ASAN (a report fails the run)"
cmake -S "$ROOT" -B "$ASAN" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPython_EXECUTABLE="$PY" \
  -DLOADERSIM_BUILD_TESTS=ON -DLOADERSIM_WARNINGS_AS_ERRORS=ON -DLOADERSIM_SANITIZE=address,undefined >/dev/null
cmake --build "$ASAN" -j "$(nproc)"
ctest --test-dir "$ASAN" --output-on-failure -j "$(nproc)" -E cmake_package_consumer  # the consumer: plain flags

log "fuzzing: each libFuzzer target for 30 s on its corpus, under ASan and UBSan (clang-14, build/fuzz)"
"$PY" scripts/fuzz_campaign.py --seconds 30
