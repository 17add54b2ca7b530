#!/bin/sh
# A class of submissions spread over a job array (docs/shader-interface.md):
#   sbatch --array=1-N scripts/slurm/validate.sbatch SCENE BINDINGS 'CLASS/*' OUT [OPTIONS...]
# Task I validates the submissions of shard I/N (by a hash of each folder's
# name) into OUT/shard-I. One task again, alone, names its shard (an array
# of one task has SLURM_ARRAY_TASK_COUNT=1):
#   sbatch --array=2 scripts/slurm/validate.sbatch SCENE BINDINGS 'CLASS/*' OUT --shard 2/N
#SBATCH --job-name=shadediff-validate
#SBATCH --cpus-per-task=1
set -eu
scene=$1
bindings=$2
submissions=$3
out=$4
shift 4
exec shadediff validate "$scene" --bindings "$bindings" --submissions "$submissions" \
    --jobs "${SLURM_CPUS_PER_TASK:-1}" -o "$out/shard-$SLURM_ARRAY_TASK_ID" "$@"
