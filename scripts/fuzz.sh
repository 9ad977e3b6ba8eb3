#!/usr/bin/env bash
# Runs every libFuzzer target of a LEASH_FUZZ build (BUILD_DIR/fuzz/fuzz_*) for a set time each, from a
# fresh corpus of its seeds (tests/fuzz/seeds/<name>.txt); exits 1 on any finding and prints where the
# input that caused it is. Builds nothing: configure and build BUILD_DIR first (scripts/test.sh
# --sanitize does both). tests/fuzz/README.md says how to reproduce a finding.
#
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET] [BUILD_DIR]      (defaults: 60, build-sanitize)
# Environment: LEASH_FUZZ_JOBS     targets run at once (default: the number of cores)
#              LEASH_FUZZ_TARGETS  extended regex of target names to run (default: all)
#              LEASH_SHARED_DIR    the shared data folder for seed lines starting with ../shared/
#                                  (default: ../shared beside the clone; absent: those seeds are skipped)
#
# Per input limits: -timeout 30 s, -rss_limit_mb 2048, -max_len 65536 bytes (longer seeds are cut
# there). A finding is a crash, a sanitizer report, an exception other than leash's InputError /
# ParamError (the targets abort on it), a leak, a timeout or memory beyond the limit.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
seconds=${1:-60}
build=${2:-build-sanitize}
jobs=${LEASH_FUZZ_JOBS:-$(nproc)}
only=${LEASH_FUZZ_TARGETS:-.}
shared=${LEASH_SHARED_DIR:-$root/../shared}

targets=()
for exe in "$build"/fuzz/fuzz_*; do
  [ -x "$exe" ] || continue
  name=$(basename "$exe")
  [[ $name =~ $only ]] && targets+=("$name")
done
if [ ${#targets[@]} -eq 0 ]; then
  echo "fuzz.sh: no fuzz targets matching '$only' in $build/fuzz (configure with -DLEASH_FUZZ=ON and build)" >&2
  exit 1
fi

work="$build/fuzz/run"
mkdir -p "$work"

# Copies the seeds listed in tests/fuzz/seeds/<name>.txt into the fresh corpus folder $2.
copy_seeds() {
  local list="tests/fuzz/seeds/$1.txt" corpus=$2 line path n=0
  mkdir -p "$corpus"
  if [ ! -f "$list" ]; then
    echo "fuzz.sh: $1: no seed list $list; starting from an empty corpus"
    return
  fi
  while IFS= read -r line || [ -n "$line" ]; do
    line=${line%%#*}
    line=$(echo "$line" | xargs)
    [ -z "$line" ] && continue
    case $line in
      ../shared/*) line="$shared/${line#../shared/}" ;;
    esac
    for path in $line; do  # the line's glob, expanded here
      if [ -f "$path" ]; then
        cp "$path" "$corpus/seed_${n}_$(basename "$path")"
        n=$((n + 1))
      else
        echo "fuzz.sh: $1: seed $path not found, skipped"
      fi
    done
  done < "$list"
  echo "fuzz.sh: $1: $n seed files"
}

# Runs one target; its log, corpus and findings are under $work/<name>/, the fuzzer's exit status in
# $work/<name>/exit_status. (The status is kept in a file, not taken from `wait PID`: bash forgets a
# finished job's status when a later child reuses its PID, and the polling loop below forks about
# three processes a second, so 10-minute runs wrapped the PID space and a clean run failed with
# "wait: pid N is not a child of this shell".)
run_target() {
  local name=$1 dir="$work/$1" rc=0
  rm -rf "$dir"
  mkdir -p "$dir/findings"
  copy_seeds "${name#fuzz_}" "$dir/corpus"
  "$build/fuzz/$name" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2048 -max_len=65536 \
    -close_fd_mask=3 -print_final_stats=1 -artifact_prefix="$dir/findings/" "$dir/corpus" > "$dir/log.txt" 2>&1 \
    || rc=$?
  echo "$rc" > "$dir/exit_status"
}

names=()
for name in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do sleep 1; done
  echo "fuzz.sh: $name for ${seconds} s"
  run_target "$name" &
  names+=("$name")
done
wait

failed=0
for name in "${names[@]}"; do
  dir="$work/$name"
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log.txt" | tail -1)
  findings=$(find "$dir/findings" -maxdepth 1 -type f ! -name 'slow-unit-*' | sort)
  rc=$(cat "$dir/exit_status" 2>/dev/null || echo "none")
  if [ -n "$findings" ] || [ "$rc" != 0 ] || ! grep -q '^stat::number_of_executed_units' "$dir/log.txt"; then
    failed=1
    echo "fuzz.sh: $name: FINDING after ${execs:-?} executions (exit status $rc); log $dir/log.txt"
    tail -n 30 "$dir/log.txt" | sed 's/^/    /'
    for f in $findings; do
      echo "fuzz.sh: $name: input saved as $f; reproduce: $build/fuzz/$name $f"
      "$build/fuzz/$name" "$f" 2>&1 | grep -E 'FINDING|ERROR|SUMMARY|runtime error' | head -5 | sed 's/^/    /' || true
    done
  else
    echo "fuzz.sh: $name: ${execs} executions in ${seconds} s, no finding"
  fi
done
if [ "$failed" -ne 0 ]; then
  echo "fuzz.sh: findings (see above)" >&2
  exit 1
fi
echo "fuzz.sh: ${#names[@]} targets, no finding"
