#!/usr/bin/env bash
# examples/cluster/sweep.sbatch on a real Slurm: a one-node cluster on this
# machine (Debian's slurm-wlm and munge, installed with apt-get when
# missing), its daemons run as root from a temporary folder (munge key,
# slurm.conf, state, spool, logs; no systemd, no cgroups), the recipe
# submitted with `sbatch --array=1-4 --wait`, the four shards merged with
# `gridnav merge`, compared byte for byte (sweep.lock aside) with the same
# sweep run unsharded. The daemons are stopped and the folder removed on
# exit, however it exits. Run it as root (or with password-less sudo):
#
#   bash tests/cluster/slurm.sh
set -euo pipefail
# shellcheck source=tests/cluster/common.sh
. "$(dirname "$0")/common.sh"

# The daemons run as root (slurmd starts each job as its user): not root,
# build gridnav as this user, then run the rest under sudo -n.
if [ "$(id -u)" -ne 0 ]; then
  if ! command -v sudo >/dev/null 2>&1 || ! sudo -n true 2>/dev/null; then
    die "needs root: slurmd and munged run as root (run it as root, or give this user password-less sudo)"
  fi
  gridnav_binary
  exec sudo -n env GRIDNAV_CLUSTER_BIN="$GRIDNAV" PATH="$PATH" bash "$0" "$@"
fi

missing=0
for c in munged munge slurmctld slurmd sbatch sinfo squeue scancel; do
  command -v "$c" >/dev/null 2>&1 || missing=1
done
if [ "$missing" -ne 0 ]; then
  apt_install slurm-wlm munge
  for c in munged munge slurmctld slurmd sbatch sinfo squeue scancel; do
    command -v "$c" >/dev/null 2>&1 || die "$c still missing after installing slurm-wlm and munge"
  done
fi
# Installing them starts no daemon without systemd; a munged or Slurm the
# system runs anyway is left alone: this cluster has its own key, socket,
# ports and state.

if [ -n "${GRIDNAV_CLUSTER_BIN:-}" ]; then
  export GRIDNAV=$GRIDNAV_CLUSTER_BIN
else
  gridnav_binary
fi

tmp=$(mktemp -d "${TMPDIR:-/tmp}/gridnav-slurm.XXXXXX")
pids=()
cluster_up=0
stop() {
  local rc=$?
  set +e
  if [ "$cluster_up" -eq 1 ]; then
    # Jobs first (slurmstepd outlives slurmd), then the daemons.
    scancel --quiet --user=root >/dev/null 2>&1
    for _ in $(seq 20); do
      [ -z "$(squeue -h -o %A 2>/dev/null)" ] && break
      sleep 0.5
    done
  fi
  local i
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    kill "${pids[i]}" 2>/dev/null
    wait "${pids[i]}" 2>/dev/null
  done
  rm -rf "$tmp"
  report_and_exit "$rc"
}
trap stop EXIT
trap 'exit 130' INT TERM

# The daemons' logs, shown when something fails.
logs() {
  for f in "$tmp"/log/*; do
    echo "--- $f (last lines)" >&2
    tail -n 15 "$f" >&2
  done
}
fail() {
  logs
  die "$@"
}

# Two free TCP ports for slurmctld and slurmd (not the default 6817/6818,
# which a system Slurm may hold).
port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
ports=()
for p in $(seq 16817 16899); do
  if port_free "$p"; then
    ports+=("$p")
    [ "${#ports[@]}" -eq 2 ] && break
  fi
done
[ "${#ports[@]}" -eq 2 ] || die "no two free ports in 16817-16899"

mkdir -p "$tmp"/{munge,state,spool,log,run,work}
chmod 700 "$tmp"/munge

# munge: a fresh key, its own socket.
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
socket="$tmp/munge/munge.socket"
munged --foreground --force --key-file="$tmp/munge/munge.key" --socket="$socket" \
  --pid-file="$tmp/run/munged.pid" --seed-file="$tmp/munge/munged.seed" \
  --log-file="$tmp/log/munged.log" >"$tmp/log/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do
  [ -S "$socket" ] && break
  kill -0 "${pids[-1]}" 2>/dev/null || fail "munged exited"
  sleep 0.1
done
munge -n -S "$socket" | unmunge -S "$socket" >/dev/null 2>&1 || fail "munge cannot encode and decode a credential"

# slurm.conf: one node, localhost, with this machine's CPUs and a memory
# well under its own; no cgroups (proctrack/linuxproc, task/none), no
# accounting; everything under the temporary folder.
cpus=$(nproc)
mem=$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 / 2 }' /proc/meminfo)
[ "$mem" -ge 100 ] || mem=100
export SLURM_CONF="$tmp/slurm.conf"
cat >"$SLURM_CONF" <<EOF
ClusterName=gridnav-test
SlurmctldHost=localhost
SlurmctldPort=${ports[0]}
SlurmdPort=${ports[1]}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/run/slurmctld.pid
SlurmdPidFile=$tmp/run/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF

slurmctld -D -i -f "$SLURM_CONF" >"$tmp/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N localhost -f "$SLURM_CONF" >"$tmp/log/slurmd.out" 2>&1 &
pids+=($!)

# Wait until the node is idle (up to 60 s).
state=""
for _ in $(seq 120); do
  for p in "${pids[@]}"; do
    kill -0 "$p" 2>/dev/null || fail "a daemon exited (pid $p)"
  done
  state=$(sinfo -h -N -n localhost -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || fail "node localhost not idle after 60 s (sinfo: '${state:-no answer}')"
cluster_up=1
say "$(elapsed) s: slurm up, node localhost idle ($cpus CPUs, ${mem} MB), slurmctld :${ports[0]}, slurmd :${ports[1]}"

# The recipe, as documented: SPEC and GRIDNAV from the environment (sbatch
# passes it on), the shards in the submitting folder.
work="$tmp/work"
cd "$work"
export SPEC="$spec"
if ! timeout 300 sbatch --quiet --wait --array=1-4 "$repo/examples/cluster/sweep.sbatch"; then
  for f in "$work"/slurm-*.out; do
    [ -f "$f" ] && { echo "--- $f" >&2; cat "$f" >&2; }
  done
  fail "sbatch --array=1-4 --wait examples/cluster/sweep.sbatch failed (or took over 300 s)"
fi
for i in 1 2 3 4; do
  [ -s "part$i/runs.csv" ] || fail "the array task $i wrote no part$i/runs.csv"
done
outs=(slurm-*.out)
say "$(elapsed) s: sbatch --array=1-4 --wait: 4 shards done (${#outs[@]} task logs)"

"$GRIDNAV" merge --quiet merged part1 part2 part3 part4 || die "gridnav merge failed"
"$GRIDNAV" sweep --spec "$SPEC" --no-timing --quiet --out full || die "the unsharded sweep failed"
same_sweep merged full
