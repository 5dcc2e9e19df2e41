#!/bin/bash
# One shard of a hexadob Monte Carlo campaign per task of a Slurm job array.
#
#   sbatch --array=1-N campaign.sbatch SCENARIO.toml RUNS SEED OUT
#
# Task I of the array runs shard I/N (hexadob takes it from
# SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT) into
# OUT/shard-I; merge.sbatch then merges the N folders into OUT/merged, the
# files one unsharded run writes. HEXADOB is the hexadob binary (default:
# hexadob on PATH). Run k depends on (SEED, k) alone, so the result does not
# depend on N, on the nodes or on the order the tasks run in.
#SBATCH --job-name=hexadob-mc
#SBATCH --array=1-4
#SBATCH --cpus-per-task=1
#SBATCH --output=hexadob-mc-%A_%a.out
set -euo pipefail
scenario="${1:?usage: sbatch --array=1-N campaign.sbatch SCENARIO.toml RUNS SEED OUT}"
runs="${2:?RUNS missing}"
seed="${3:?SEED missing}"
out="${4:?OUT missing}"
# One rayon thread per CPU Slurm gave the task.
export RAYON_NUM_THREADS="${SLURM_CPUS_PER_TASK:-1}"
mkdir -p "$out"
exec "${HEXADOB:-hexadob}" montecarlo "$scenario" --runs "$runs" --seed "$seed" \
    --out "$out/shard-$SLURM_ARRAY_TASK_ID"
