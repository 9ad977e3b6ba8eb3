#!/usr/bin/env bash
# Builds and runs the tests. CI (.ci/run) runs both steps, in this order, on a clean clone.
#
#   scripts/test.sh [BUILD_DIR]              step 1: Release (the default compiler), warnings as errors,
#                                            everything built, every test (CTest). BUILD_DIR: build
#   scripts/test.sh --sanitize [BUILD_DIR]   step 2: one clang build with AddressSanitizer and
#                                            UndefinedBehaviorSanitizer (any UB finding is fatal) and the
#                                            libFuzzer targets (LEASH_FUZZ), no benchmarks; every test
#                                            except those labelled `long` or `reports`, then each fuzz target for
#                                            LEASH_CI_FUZZ_SECONDS (default 15) through scripts/fuzz.sh.
#                                            BUILD_DIR: build-sanitize
#
# Left out of step 2: the CTest label `long`, i.e. experiments.paper_claims (about 22 minutes under
# ASan; it runs the AoA experiments end to end and reaches no reader the other tests miss), the label
# `reports` (Python on fixture folders: no leash code to sanitize), and the gtest suites named `...Long`
# (whole closed-loop experiments, 20-30x slower under ASan; the short closed-loop tests and the shipped
# specs run the same components). All run in step 1. In step 2 the shipped specs run with one seed and
# 1 s scenes (LEASH_SHIPPED_SPECS_SEEDS, LEASH_SHIPPED_SPECS_DURATION_S): every spec and component is still
# built and run under the sanitizers, at a quarter of the simulated time.
set -euo pipefail
cd "$(dirname "$0")/.."
sanitize=0
if [ "${1:-}" = "--sanitize" ]; then
  sanitize=1
  shift
fi
bash scripts/install_deps.sh
if [ "$sanitize" -eq 0 ]; then
  build=${1:-build}
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DLEASH_WERROR=ON
  cmake --build "$build" -j "$(nproc)"
  ctest --test-dir "$build" --output-on-failure -j "$(nproc)"
else
  build=${1:-build-sanitize}
  CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DLEASH_WERROR=ON \
    -DLEASH_SANITIZE=ON -DLEASH_FUZZ=ON -DLEASH_BUILD_BENCH=OFF
  cmake --build "$build" -j "$(nproc)"
  UBSAN_OPTIONS=print_stacktrace=1 LEASH_SHIPPED_SPECS_SEEDS=1 LEASH_SHIPPED_SPECS_DURATION_S=1 \
    ctest --test-dir "$build" --output-on-failure -j "$(nproc)" -LE "long|reports" -E "^[A-Za-z0-9_]*Long[.]"
  bash scripts/fuzz.sh "${LEASH_CI_FUZZ_SECONDS:-15}" "$build"
fi
