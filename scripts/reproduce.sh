#!/usr/bin/env bash
# The main job: install what is missing, build in Release, reproduce the paper's AoA experiment and
# write its report. Usage: scripts/reproduce.sh [BUILD_DIR] [RESULTS_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
results=${2:-results/aoa_paper}
bash scripts/install_deps.sh
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$(nproc)" --target leash
"$build/bin/leash" run experiments/specs/aoa_paper.yaml --out "$results" || status=$?
"$build/bin/leash" report "$results"
echo "report: $(realpath "$results")/report/index.html"
exit "${status:-0}"
