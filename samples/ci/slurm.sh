#!/usr/bin/env bash
# Slurm: an array of four jobs, then the merge once all have succeeded.
#   sbatch samples/ci/slurm.sh            (from the repository root, dxr-run on the PATH)
#SBATCH --job-name=dxr-shards
#SBATCH --array=1-4
#SBATCH --cpus-per-task=8
#SBATCH --output=out/slurm-%A_%a.log
set -euo pipefail
samples/ci/shard.sh "$SLURM_ARRAY_TASK_ID" "$SLURM_ARRAY_TASK_COUNT" out
# The first task queues the merge behind the whole array.
if [ "$SLURM_ARRAY_TASK_ID" = 1 ]; then
    sbatch --dependency="afterany:$SLURM_ARRAY_JOB_ID" --job-name=dxr-merge \
        --output=out/slurm-merge-%j.log --wrap "samples/ci/merge.sh out"
fi
