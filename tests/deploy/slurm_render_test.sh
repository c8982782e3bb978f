#!/usr/bin/env bash
# A real one-node Slurm cluster on this machine (Debian's slurm-wlm and
# munge, started here in a private folder on ports of their own), the job
# array of deploy/slurm/render.sbatch submitted to it over a small shot, and
# its frames compared with a single process's render of the same shot: they
# must be equal, bit for bit.
# Exits 77 (skipped) with the reason when Slurm cannot start here: the
# packages are not installed, or not run as root (slurmd starts job steps as
# the submitting user).
# Usage: slurm_render_test.sh SOURCE_DIR FINRAY_BINARY WORK_DIR
set -euo pipefail
src=$1 finray=$2 work=$3
skip() { echo "skipped: $*"; exit 77; }
for tool in munged slurmctld slurmd sbatch sinfo; do
  command -v "$tool" >/dev/null 2>&1 || skip "$tool is not installed (Debian: apt-get install slurm-wlm munge)"
done
[ "$(id -u)" = 0 ] || skip "a one-node Slurm needs root here (slurmd runs each job as its user)"

rm -rf "$work" && mkdir -p "$work"/{state,spool,log}
work=$(cd "$work" && pwd)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT

# munge: a fresh key, its own socket.
dd if=/dev/urandom of="$work/munge.key" bs=1024 count=1 2>/dev/null
chmod 400 "$work/munge.key"
socket="$work/munge.socket"
munged --force --foreground --key-file="$work/munge.key" --socket="$socket" --pid-file="$work/munged.pid" \
  --log-file="$work/log/munged.log" --seed-file="$work/munged.seed" 2>"$work/log/munged.out" &
pids+=($!)

host=$(hostname -s)
cpus=$(nproc)
memory=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2 ))  # MB: half of this machine's
base_port=$((20000 + $$ % 10000))
cat > "$work/slurm.conf" <<CONF
ClusterName=finray-test
SlurmctldHost=$host
SlurmctldPort=$base_port
SlurmdPort=$((base_port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
NodeName=$host CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
for i in $(seq 50); do [ -S "$socket" ] && break; sleep 0.1; done
[ -S "$socket" ] || skip "munged did not start: $(tail -2 "$work/log/munged.log" 2>/dev/null)"
slurmctld -D -f "$SLURM_CONF" >"$work/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$work/log/slurmd.out" 2>&1 &
pids+=($!)
state=
for i in $(seq 100); do
  state=$(sinfo -h -N -o %t 2>/dev/null | head -1 || true)
  [ "$state" = idle ] && break
  sleep 0.2
done
[ "$state" = idle ] || skip "the one-node cluster did not come up (node state \"$state\"): $(tail -3 "$work/log/slurmctld.log" "$work/log/slurmd.log" 2>/dev/null | tr '\n' ' ')"
echo "one-node Slurm up on $host ($cpus CPUs)"

# A small shot: 6 frames of the default scene, small and quick.
cat > "$work/shot.json" <<SCENE
{ "extends": "$src/scenes/tuna_swim.json",
  "image": { "width": 96, "height": 54, "spp": 4 },
  "frames": { "count": 6 } }
SCENE
cd "$src"
SCENE="$work/shot.json" OUT="$work/slurm" FINRAY="$finray" \
  sbatch --wait --array=0-2 --cpus-per-task=1 --mem=512M --output="$work/log/task_%a.log" deploy/slurm/render.sbatch
"$finray" render "$work/shot.json" --out "$work/single" --threads 2
n=0
for f in "$work"/single/frame_*; do
  cmp "$f" "$work/slurm/$(basename "$f")" || { echo "FAIL: $(basename "$f") differs between Slurm and one process"; exit 1; }
  n=$((n + 1))
done
[ "$n" -eq 6 ] || { echo "FAIL: $n frames, expected 6"; exit 1; }
[ "$(ls "$work/slurm" | grep -c '^frame_')" -eq 6 ] || { echo "FAIL: Slurm wrote $(ls "$work/slurm")"; exit 1; }
echo "ok: 3 Slurm array tasks rendered the 6 frames, each equal bit for bit to one process's"
