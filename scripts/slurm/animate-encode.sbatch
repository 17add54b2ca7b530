#!/bin/sh
# The video of an animation's frames, in a job that waits for the array:
#   array=$(sbatch --parsable --array=1-N scripts/slurm/animate.sbatch SCENE OUT [OPTIONS...])
#   sbatch --dependency=afterany:$array scripts/slurm/animate-encode.sbatch OUT
# OUT gets figures.csv, the plot, the video and index.html; a task that
# failed or was killed leaves frames missing, which encode names (exit 4).
#SBATCH --job-name=shadediff-animate-encode
set -eu
out=$1
shift
exec shadediff animate encode "$out" "$@"
