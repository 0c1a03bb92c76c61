#!/usr/bin/env bash
# gridnav's sweep with GNU parallel: shard I of 4 into the folder partI
# (I from `::: 1 2 3 4`), then the merge into merged/, all in the current
# folder. On this machine by default; over hosts that share this folder
# with HOSTS=host1,host2 (each with gridnav at $GRIDNAV, run in this
# folder). Run from the repository root (or set SPEC to the spec's path):
#
#   GRIDNAV=target/release/gridnav bash examples/cluster/parallel.sh
#
# GRIDNAV names the gridnav binary (default: gridnav on PATH).
set -euo pipefail
export GRIDNAV=${GRIDNAV:-gridnav}
export SPEC=${SPEC:-examples/cluster/sweep.toml}
remote=()
if [ -n "${HOSTS:-}" ]; then
  remote=(-S "$HOSTS" --wd "$PWD" --env GRIDNAV --env SPEC)
fi
# --halt now,fail=1: the first failed shard stops the others, and parallel
# exits non-zero. The single quotes are meant: the shell parallel starts for
# each shard expands $GRIDNAV, $SPEC and $I.
# shellcheck disable=SC2016
parallel --will-cite --halt now,fail=1 "${remote[@]}" \
  'I={}; "$GRIDNAV" sweep --spec "$SPEC" --no-timing --quiet --shard "$I/4" --out "part$I"' ::: 1 2 3 4
"$GRIDNAV" merge --quiet merged part1 part2 part3 part4
