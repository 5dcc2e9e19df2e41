#!/bin/bash
# The merge step of campaign.sbatch: OUT/shard-* into OUT/merged.
#
#   sbatch --dependency=afterok:JOBID merge.sbatch OUT
#
# hexadob merge refuses (exit 2, naming the folder) shards of another
# campaign, a missing or repeated shard and missing or foreign rows.
#SBATCH --job-name=hexadob-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=hexadob-merge-%j.out
set -euo pipefail
out="${1:?usage: sbatch merge.sbatch OUT}"
exec "${HEXADOB:-hexadob}" merge "$out"/shard-* --out "$out/merged"
