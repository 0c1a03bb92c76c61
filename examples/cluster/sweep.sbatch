#!/usr/bin/env bash
# gridnav's sweep on Slurm: one array task a shard, shard I of 4 (I is
# $SLURM_ARRAY_TASK_ID) into the folder partI, in the folder sbatch was run
# from. Submit from the repository root (or set SPEC to the spec's path),
# then merge the four shards once they are all done:
#
#   jid=$(sbatch --parsable examples/cluster/sweep.sbatch)
#   sbatch --dependency=afterok:$jid --wrap 'gridnav merge merged part1 part2 part3 part4'
#
# GRIDNAV names the gridnav binary (default: gridnav on PATH); sbatch
# passes the submitting shell's environment to the tasks.
#SBATCH --job-name=gridnav-sweep
#SBATCH --array=1-4
#SBATCH --ntasks=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
GRIDNAV=${GRIDNAV:-gridnav}
SPEC=${SPEC:-examples/cluster/sweep.toml}
I=$SLURM_ARRAY_TASK_ID
"$GRIDNAV" sweep --spec "$SPEC" --no-timing --quiet --shard "$I/4" --out "part$I"
