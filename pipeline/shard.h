// Which part of a job this process does: `--shard I/N` (1-based), else a
// Slurm job array's task, else all of it. suite, validate --submissions and
// animate share it, so every sharded command reads the same variables.
#pragma once

#include <string>
#include <vector>

namespace shadediff::pipeline {

struct Shard {
    int index = 1;  // 1 <= index <= count
    int count = 1;
};

// From FLAG ("I/N"; empty: not given), else from SLURM_ARRAY_TASK_ID counted
// from SLURM_ARRAY_TASK_MIN, of SLURM_ARRAY_TASK_COUNT, else 1/1. Throws
// Error(Usage) "--shard ...: expected I/N" for a malformed flag or a
// variable that is not a whole number. (`sbatch --array=2` alone sets
// SLURM_ARRAY_TASK_COUNT=1: a rerun of one task passes --shard.)
Shard chooseShard(const std::string& flag);

// "1-3", "1, 3", "1-4, 6": shard numbers (sorted) for people.
std::string describeShards(const std::vector<int>& shards);

}  // namespace shadediff::pipeline
