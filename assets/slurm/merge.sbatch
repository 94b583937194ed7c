#!/bin/sh
# SPDX-License-Identifier: MIT
# The last step of a sharded sweep: merges $SHARDS/shard_*.csv into $OUT.
# Submit it to run after the array (submit.sh does):
#
#   sbatch --dependency=afterok:ARRAY_JOB_ID assets/slurm/merge.sbatch
#SBATCH --job-name=amphibox-merge
#SBATCH --ntasks=1
#SBATCH --output=amphibox-merge-%j.log
set -eu
: "${AMPHIBOX:?}" "${SHARDS:?}" "${OUT:?set OUT to the merged CSV}"
exec "$AMPHIBOX" merge "$OUT" "$SHARDS"/shard_*.csv
