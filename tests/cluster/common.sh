# shellcheck shell=bash
# Helpers for tests/cluster/slurm.sh and tests/cluster/parallel.sh (sourced,
# not run): messages, root for apt-get, the gridnav binary, the comparison
# of a merged sweep with the unsharded one, and the clock.

repo=$(git -C "$(dirname "${BASH_SOURCE[0]}")" rev-parse --show-toplevel)
# shellcheck disable=SC2034 # used by the scripts that source this file
spec="$repo/examples/cluster/sweep.toml"
name=$(basename "$0" .sh)
clock_start=$EPOCHREALTIME

say() { echo "$name: $*"; }
die() {
  echo "$name: error: $*" >&2
  exit 1
}

# The seconds since the script began, one decimal.
elapsed() { awk -v a="$clock_start" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.1f", b - a }'; }

# Runs a command as root: directly when root, else through sudo -n (never a
# password prompt); fails when neither is possible.
as_root() {
  if [ "$(id -u)" -eq 0 ]; then
    "$@"
  elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
    sudo -n "$@"
  else
    die "needs root to run '$*' (not root, and no password-less sudo)"
  fi
}

# Installs Debian packages with apt-get (update, then install -y).
apt_install() {
  command -v apt-get >/dev/null 2>&1 || die "$* missing and no apt-get to install them (not Debian?): install them yourself"
  say "installing $* with apt-get"
  as_root apt-get update -qq || die "apt-get update failed"
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$@" >/dev/null ||
    die "apt-get install $* failed"
}

# GRIDNAV: the repository's release build, built when missing (the cargo
# lock makes this wait while another build runs).
gridnav_binary() {
  GRIDNAV="$repo/target/release/gridnav"
  if [ ! -x "$GRIDNAV" ]; then
    command -v cargo >/dev/null 2>&1 || die "$GRIDNAV missing and no cargo to build it"
    say "building $GRIDNAV (cargo build --release)"
    (cd "$repo" && cargo build --release --quiet --bin gridnav) || die "cargo build --release failed"
  fi
  export GRIDNAV
}

# Fails unless folder $1 (merged shards) holds exactly folder $2's files
# (the unsharded sweep), byte for byte, but sweep.lock (its last writer).
same_sweep() {
  [ -s "$1/runs.csv" ] || die "$1 has no runs.csv"
  [ -s "$2/runs.csv" ] || die "$2 has no runs.csv"
  if ! diff -r -x sweep.lock "$1" "$2" >"$1.diff" 2>&1; then
    head -n 40 "$1.diff" >&2
    die "the merged shards ($1) differ from the unsharded sweep ($2)"
  fi
  local files=0 f
  for f in "$2"/*; do
    [ "${f##*/}" = sweep.lock ] || files=$((files + 1))
  done
  say "merged shards = unsharded sweep, byte for byte ($files files, $(($(wc -l <"$2/runs.csv") - 1)) runs; sweep.lock aside)"
}

# Says whether the script passed, and in how long, then exits with $1 (the
# EXIT trap's status).
report_and_exit() {
  local rc=$1
  if [ "$rc" -eq 0 ]; then
    say "passed in $(elapsed) s"
  else
    echo "$name: FAILED after $(elapsed) s" >&2
  fi
  exit "$rc"
}
