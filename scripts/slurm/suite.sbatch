#!/bin/sh
# One shard of a suite per task of a job array (docs/suite.md):
#   sbatch --array=1-N scripts/slurm/suite.sbatch MANIFEST OUT [SUITE OPTIONS...]
# Task I runs shard I/N (SLURM_ARRAY_TASK_ID of SLURM_ARRAY_TASK_COUNT) into
# OUT/shard-I. One task again, alone, names its shard (an array of one task
# has SLURM_ARRAY_TASK_COUNT=1):
#   sbatch --array=2 scripts/slurm/suite.sbatch MANIFEST OUT --shard 2/N
#SBATCH --job-name=shadediff-suite
#SBATCH --cpus-per-task=1
set -eu
manifest=$1
out=$2
shift 2
exec shadediff suite "$manifest" --threads "${SLURM_CPUS_PER_TASK:-1}" \
    -o "$out/shard-$SLURM_ARRAY_TASK_ID" "$@"
