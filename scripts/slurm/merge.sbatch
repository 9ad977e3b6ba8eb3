#!/usr/bin/env bash
# Merges the N shard folders a sweep.sbatch array wrote into OUT/merged (submit.sh submits it to run after
# every task of the array, whatever their exit codes):
#   sbatch --dependency=afterany:ARRAY_JOB_ID merge.sbatch LEASH OUT N
# Exit code: leash merge's (0 ok, 1 some runs failed, 2 a shard missing or not of the same sweep).
#SBATCH --job-name=leash-merge
#SBATCH --cpus-per-task=1
set -euo pipefail

if [ $# -ne 3 ]; then
  echo "usage: sbatch --dependency=afterany:ARRAY_JOB_ID $0 LEASH OUT N" >&2
  exit 2
fi
leash=$1 out=$2 count=$3
shards=()
for ((k = 1; k <= count; k++)); do shards+=("$out/shard-$k-of-$count"); done
exec "$leash" merge "$out/merged" "${shards[@]}"
