#!/bin/sh
# SPDX-License-Identifier: MIT
# One shard of a sweep per task of a Slurm job array. Submit with the sweep,
# the program and the folder for the shards in the environment:
#
#   AMPHIBOX=/path/to/amphibox SWEEP="sweep motor.omega 10 50 0.5" SHARDS=out \
#     sbatch --array=1-4 assets/slurm/sweep.sbatch
#
# Task K of N writes $SHARDS/shard_K.csv (sweep ... shard K/N); merge.sbatch
# (or `amphibox merge`) puts them together. On a real cluster add your
# partition, time limit and account (#SBATCH -p, -t, -A) and, for big
# shards, --cpus-per-task to let each one use more threads.
#SBATCH --job-name=amphibox-sweep
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --output=amphibox-sweep-%A_%a.log
set -eu
: "${AMPHIBOX:?set AMPHIBOX to the amphibox program}" "${SWEEP:?set SWEEP to the sweep command}" "${SHARDS:?set SHARDS to a folder}"
K=${SLURM_ARRAY_TASK_ID:?run this as a job array (sbatch --array=1-N)}
N=${SLURM_ARRAY_TASK_COUNT:?}
exec "$AMPHIBOX" -c "$SWEEP shard $K/$N threads ${SLURM_CPUS_PER_TASK:-1} out $SHARDS/shard_$K.csv"
