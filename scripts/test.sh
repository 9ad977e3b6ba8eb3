#!/usr/bin/env bash
# Builds and runs the tests. CI (.ci/run) runs both steps, in this order, on a clean clone.
#
#   scripts/test.sh [BUILD_DIR]              step 1: Release (the default compiler), warnings as errors,
#                                            everything built, every test (CTest). BUILD_DIR: build
#   scripts/test.sh --sanitize [BUILD_DIR]   step 2: one clang build with AddressSanitizer and
#                                            UndefinedBehaviorSanitizer (any UB finding is fatal) and the
#                                            libFuzzer targets (LEASH_FUZZ), no benchmarks; every test
#                                            except those labelled `long`, `reports`, `specs`, `install` or
#                                            `baseline` and the `...Long` suites, then each fuzz target for
#                                            LEASH_CI_FUZZ_SECONDS (default 10) through scripts/fuzz.sh.
#                                            A unity build (CMAKE_UNITY_BUILD: up to 8 sources of a
#                                            target compiled as one), about 40 % less compile time,
#                                            so two sources of one target must not define the same
#                                            internal name; step 1 compiles each source on its own,
#                                            which keeps every file's includes honest.
#                                            BUILD_DIR: build-sanitize
#
# Left out of step 2: the CTest label `long`, i.e. experiments.paper_claims (about 22 minutes under
# ASan; it runs the AoA experiments end to end and reaches no reader the other tests miss), the label
# `reports` (Python on fixture folders: no leash code to sanitize), the label `specs` (every shipped spec
# end to end, 230-300 s under ASan and growing with each spec; every registered tracker and planner runs
# under the sanitizers in TruthScrub.*, every kind in its own tests), the label `install` (the package
# installed and an example project compiled against it: a build check, no leash code runs that the other
# tests do not run), the label `baseline` (the smoke specs against their committed baselines, Release
# measurements whose runtime ratios do not hold under ASan), and the gtest suites named `...Long`
# (closed-loop behaviour: whole experiments and multi-second tracker or planner scenarios, 20-30x slower
# under ASan, 7-26 s each there; the components they drive run under the sanitizers in TruthScrub.* and
# in their own short tests). All of them run in step 1.
set -euo pipefail
cd "$(dirname "$0")/.."
sanitize=0
if [ "${1:-}" = "--sanitize" ]; then
  sanitize=1
  shift
fi
# lap NAME: prints how long the step since the previous lap took (CI logs show where the time goes).
lap_start=$SECONDS
lap() {
  echo "scripts/test.sh: $1 took $((SECONDS - lap_start)) s"
  lap_start=$SECONDS
}
bash scripts/install_deps.sh
lap "dependency check"
if [ "$sanitize" -eq 0 ]; then
  build=${1:-build}
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DLEASH_WERROR=ON
  cmake --build "$build" -j "$(nproc)"
  lap "Release build"
  ctest --test-dir "$build" --output-on-failure -j "$(nproc)"
  lap "Release tests"
else
  build=${1:-build-sanitize}
  CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DLEASH_WERROR=ON \
    -DLEASH_SANITIZE=ON -DLEASH_FUZZ=ON -DLEASH_BUILD_BENCH=OFF -DCMAKE_UNITY_BUILD=ON
  cmake --build "$build" -j "$(nproc)"
  lap "sanitizer build"
  UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir "$build" --output-on-failure -j "$(nproc)" -LE "long|reports|specs|install|baseline" -E "^[A-Za-z0-9_]*Long[.]"
  lap "sanitizer tests"
  bash scripts/fuzz.sh "${LEASH_CI_FUZZ_SECONDS:-10}" "$build"
  lap "fuzzing"
fi
