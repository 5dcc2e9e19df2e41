#!/bin/bash
# Submits a sharded campaign and its merge, and waits for the merge:
#
#   bash examples/slurm/run.sh SHARDS SCENARIO.toml RUNS SEED OUT
#
# e.g. bash examples/slurm/run.sh 8 my-airframe.toml 100000 1 results/mc
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
shards="${1:?usage: run.sh SHARDS SCENARIO.toml RUNS SEED OUT}"
out="${5:?usage: run.sh SHARDS SCENARIO.toml RUNS SEED OUT}"
job="$(sbatch --parsable --array="1-$shards" "$here/campaign.sbatch" "$2" "$3" "$4" "$out")"
echo "campaign: job array ${job%%;*} (shards 1-$shards)"
sbatch --parsable --wait --dependency="afterok:${job%%;*}" "$here/merge.sbatch" "$out"
echo "merged: $out/merged"
