#!/usr/bin/env bash
# Runs a leash spec on a Slurm cluster as N shards and merges them:
#   scripts/slurm/submit.sh [-l LEASH] SPEC OUT N [leash run options...] [-- sbatch options...]
# submits a job array of N tasks (sweep.sbatch: shard k of N into OUT/shard-k-of-N) and a job that runs after
# all of them (merge.sbatch: OUT/merged, the folder an unsharded `leash run` writes). LEASH defaults to
# build/bin/leash of this checkout; OUT must be on a file system every node sees. Options after `--` go to
# both sbatch calls (e.g. --partition=..., --time=...). Prints the two job ids ("ARRAY_ID MERGE_ID").
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
leash="$here/../../build/bin/leash"
if [ "${1:-}" = "-l" ]; then
  leash=$2
  shift 2
fi
if [ $# -lt 3 ]; then
  echo "usage: $0 [-l LEASH] SPEC OUT N [leash run options...] [-- sbatch options...]" >&2
  exit 2
fi
spec=$1 out=$2 count=$3
shift 3
if ! [[ "$count" =~ ^[0-9]+$ ]] || [ "$count" -lt 1 ] || [ "$count" -gt 10000 ]; then
  echo "$0: N $count: expected an integer in [1, 10000] (shards)" >&2
  exit 2
fi
run_options=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  run_options+=("$1")
  shift
done
[ "${1:-}" = "--" ] && shift
sbatch_options=("$@")

leash=$(realpath "$leash")
spec=$(realpath "$spec")
mkdir -p "$out"
out=$(realpath "$out")
# Bad input (the spec, its --set overrides) fails here, before anything is queued.
validate_options=()
for ((i = 0; i < ${#run_options[@]}; i++)); do
  case "${run_options[i]}" in
    --set) validate_options+=(--set "${run_options[i + 1]:-}"); i=$((i + 1)) ;;
    --set=*) validate_options+=("${run_options[i]}") ;;
  esac
done
"$leash" validate "$spec" "${validate_options[@]}" >/dev/null

array=$(sbatch --parsable --array=0-$((count - 1)) --output="$out/slurm-%A_%a.out" "${sbatch_options[@]}" \
  "$here/sweep.sbatch" "$leash" "$spec" "$out" "${run_options[@]}")
array=${array%%;*}
merge=$(sbatch --parsable --dependency=afterany:"$array" --output="$out/slurm-%j-merge.out" "${sbatch_options[@]}" \
  "$here/merge.sbatch" "$leash" "$out" "$count")
merge=${merge%%;*}
echo "$array $merge"
