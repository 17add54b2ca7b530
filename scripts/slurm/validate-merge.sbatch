#!/bin/sh
# The shards of a class merged, in a job that waits for the array:
#   array=$(sbatch --parsable --array=1-N scripts/slurm/validate.sbatch SCENE BINDINGS 'CLASS/*' OUT)
#   sbatch --dependency=afterany:$array scripts/slurm/validate-merge.sbatch OUT
# OUT/merged: class.csv, class.json, junit.xml, index.html. Exit 2 when a
# submission does not pass, 4 naming the submissions of a missing shard.
#SBATCH --job-name=shadediff-validate-merge
set -eu
out=$1
exec shadediff validate merge "$out"/shard-* -o "$out/merged"
