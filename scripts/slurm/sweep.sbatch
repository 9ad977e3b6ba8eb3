#!/usr/bin/env bash
# One shard of a leash sweep, as one task of a Slurm job array (submit.sh submits it):
#   sbatch --array=0-(N-1) sweep.sbatch LEASH SPEC OUT [leash run options...]
# Task i of an array of N runs `LEASH run SPEC --shard (i+1)/N --out OUT/shard-(i+1)-of-N`, with the options
# after OUT (--set, --seeds, --jobs ...). Without --jobs, leash runs one worker per CPU Slurm gave the task
# (SLURM_CPUS_PER_TASK, else 1). Exit code: leash's (0 ok, 1 some runs failed, 2 bad input).
#SBATCH --job-name=leash-shard
#SBATCH --cpus-per-task=1
set -euo pipefail

if [ $# -lt 3 ]; then
  echo "usage: sbatch --array=0-(N-1) $0 LEASH SPEC OUT [leash run options...]" >&2
  exit 2
fi
if [ -z "${SLURM_ARRAY_TASK_ID:-}" ] || [ -z "${SLURM_ARRAY_TASK_COUNT:-}" ]; then
  echo "sweep.sbatch: not a task of a job array (submit it with sbatch --array=0-(N-1))" >&2
  exit 2
fi
leash=$1 spec=$2 out=$3
shift 3
count=$SLURM_ARRAY_TASK_COUNT
index=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0} + 1))
jobs=()
case " $* " in
  *" --jobs "*) ;;
  *) jobs=(--jobs "${SLURM_CPUS_PER_TASK:-1}") ;;
esac
exec "$leash" run "$spec" --shard "$index/$count" --out "$out/shard-$index-of-$count" --no-progress "${jobs[@]}" "$@"
