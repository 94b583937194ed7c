#!/bin/sh
# SPDX-License-Identifier: MIT
# A sweep as N shards on Slurm, then their merge, waiting for the end:
#
#   sh assets/slurm/submit.sh N OUT.csv "sweep motor.omega 10 50 0.5 settle 15 measure 15"
#
# AMPHIBOX names the program (default: ./build/amphibox, made absolute);
# the shards go to OUT.csv's folder as shard_K.csv. Exits with the merge's
# status.
set -eu
[ $# -eq 3 ] || { echo "usage: submit.sh N OUT.csv \"sweep ...\"" >&2; exit 2; }
N=$1 OUT=$2 SWEEP=$3
here=$(cd "$(dirname "$0")" && pwd)
AMPHIBOX=$(cd "$(dirname "${AMPHIBOX:-./build/amphibox}")" && pwd)/$(basename "${AMPHIBOX:-./build/amphibox}")
SHARDS=$(cd "$(dirname "$OUT")" && pwd)
OUT=$SHARDS/$(basename "$OUT")
export AMPHIBOX SWEEP SHARDS OUT
jid=$(sbatch --parsable --array=1-"$N" "$here/sweep.sbatch")
sbatch --wait --dependency=afterok:"${jid%%;*}" "$here/merge.sbatch" >/dev/null
