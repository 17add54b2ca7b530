#!/bin/sh
# The frames of an animation spread over a job array (docs/animate.md):
#   sbatch --array=1-N scripts/slurm/animate.sbatch SCENE OUT [ANIMATE OPTIONS...]
# Task I renders the frames k with k mod N = I - 1 into OUT, one folder for
# every task (each frame is its own file). One task again, alone, names its
# shard (an array of one task has SLURM_ARRAY_TASK_COUNT=1):
#   sbatch --array=2 scripts/slurm/animate.sbatch SCENE OUT [OPTIONS...] --shard 2/N
#SBATCH --job-name=shadediff-animate
#SBATCH --cpus-per-task=1
set -eu
scene=$1
out=$2
shift 2
exec shadediff animate "$scene" --threads "${SLURM_CPUS_PER_TASK:-1}" -o "$out" "$@"
