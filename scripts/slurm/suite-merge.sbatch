#!/bin/sh
# The shards of a suite merged, in a job that waits for the array:
#   array=$(sbatch --parsable --array=1-N scripts/slurm/suite.sbatch MANIFEST OUT)
#   sbatch --dependency=afterany:$array scripts/slurm/suite-merge.sbatch OUT
# OUT/merged: suite.json, junit.xml, index.html. Exits as the merged suite:
# 2 also when a shard is missing or did not finish (OUT/merged is partial).
#SBATCH --job-name=shadediff-suite-merge
set -eu
out=$1
exec shadediff suite merge "$out"/shard-* -o "$out/merged"
