#!/usr/bin/env bash
# examples/cluster/parallel.sh with a real GNU parallel (Debian's parallel,
# installed with apt-get when missing): the recipe run as documented, in a
# temporary folder, its four shards and its merge; the merged folder
# compared byte for byte (sweep.lock aside) with the same sweep run
# unsharded. The folder is removed on exit, however it exits.
#
#   bash tests/cluster/parallel.sh
set -euo pipefail
# shellcheck source=tests/cluster/common.sh
. "$(dirname "$0")/common.sh"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/gridnav-parallel.XXXXXX")
finish() {
  local rc=$?
  rm -rf "$tmp"
  report_and_exit "$rc"
}
trap finish EXIT
trap 'exit 130' INT TERM

# GNU parallel keeps a cache in $PARALLEL_HOME (default ~/.parallel): here
# in the temporary folder, so that nothing is left behind.
export PARALLEL_HOME="$tmp/parallel-home"

# GNU parallel, not moreutils' parallel (also /usr/bin/parallel).
gnu_parallel() { command -v parallel >/dev/null 2>&1 && parallel --version 2>/dev/null | grep -q 'GNU parallel'; }
if ! gnu_parallel; then
  apt_install parallel
  gnu_parallel || die "parallel is not GNU parallel even after installing Debian's parallel"
fi

gridnav_binary

cd "$tmp"
export SPEC="$spec"
bash "$repo/examples/cluster/parallel.sh" || die "examples/cluster/parallel.sh failed"
for i in 1 2 3 4; do
  [ -s "part$i/runs.csv" ] || die "the recipe wrote no part$i/runs.csv"
done
say "$(elapsed) s: examples/cluster/parallel.sh: 4 shards and their merge done"

"$GRIDNAV" sweep --spec "$SPEC" --no-timing --quiet --out full || die "the unsharded sweep failed"
same_sweep merged full
