#!/usr/bin/env bash
# A design sweep on a real Slurm: a single-node cluster from Debian's slurm-wlm and munge on this
# machine (slurmctld and slurmd as root, a generated slurm.conf, a private munge socket and key,
# ports of its own), the array job and its dependent merge job submitted by
# scripts/slurm/submit-design.sh, waited for, and the merge's design.json compared with the run in
# one piece: byte for byte. Skips (exit 77, saying why) where the daemons cannot run here: not
# root, the packages missing, or the node never coming up. Every daemon is stopped by its PID
# file at the end, whatever happens.
# Usage: slurm_test.sh BINARY SOURCE_DIR
set -u
source "$(dirname -- "${BASH_SOURCE[0]}")/../cli/lib.sh" "$@"

skip() { echo "SKIP: $1"; exit 77; }
[ "$(id -u)" -eq 0 ] || skip "slurmctld and slurmd run as root here, and this is not root"
for c in slurmctld slurmd sbatch squeue sinfo munged; do
  command -v "$c" >/dev/null || skip "$c is missing (apt-get install slurm-wlm munge)"
done
S="$TMP/slurm"
mkdir -p "$S/state" "$S/spool" "$S/munge" "$S/munge-key"
host=$(hostname -s)
stop_all() {
  for p in "$S/slurmd.pid" "$S/slurmctld.pid" "$S/munge/munged.pid"; do
    [ -s "$p" ] && kill "$(cat "$p")" 2>/dev/null
  done
  sleep 1
  for p in "$S/slurmd.pid" "$S/slurmctld.pid" "$S/munge/munged.pid"; do
    [ -s "$p" ] && kill -9 "$(cat "$p")" 2>/dev/null
  done
  rm -rf -- "$TMP"
}
trap stop_all EXIT

# munge: a key and a socket of this test's own, munged as the munge user.
# (the socket's folder open to all, as munged requires; the key's private)
dd if=/dev/urandom of="$S/munge-key/munge.key" bs=1 count=1024 status=none
chown -R munge:munge "$S/munge" "$S/munge-key"
chmod 755 "$TMP" "$S" "$S/munge" && chmod 700 "$S/munge-key" && chmod 400 "$S/munge-key/munge.key"
runuser -u munge -- munged --socket="$S/munge/munge.socket" --key-file="$S/munge-key/munge.key" \
  --pid-file="$S/munge/munged.pid" --log-file="$S/munge/munged.log" \
  --seed-file="$S/munge/munged.seed" || skip "munged does not start: $(tail -2 "$S/munge/munged.log" 2>/dev/null)"

port=$((20000 + RANDOM % 20000))
mem=$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)
cat >"$S/slurm.conf" <<EOF
ClusterName=pipeclimb-test
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$S/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$S/state
SlurmdSpoolDir=$S/spool
SlurmctldPidFile=$S/slurmctld.pid
SlurmdPidFile=$S/slurmd.pid
SlurmctldLogFile=$S/slurmctld.log
SlurmdLogFile=$S/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
NodeName=$host CPUs=$(nproc) RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$S/slurm.conf"
slurmctld -f "$S/slurm.conf" || skip "slurmctld does not start: $(tail -3 "$S/slurmctld.log" 2>/dev/null)"
slurmd -f "$S/slurm.conf" || skip "slurmd does not start: $(tail -3 "$S/slurmd.log" 2>/dev/null)"
up=0
for _ in $(seq 1 60); do
  if sinfo -h -o %T 2>/dev/null | grep -Eq '^(idle|mixed|allocated)'; then up=1; break; fi
  sleep 0.5
done
[ "$up" = 1 ] || skip "the node never became idle: $(sinfo 2>&1 | tail -1); $(tail -2 "$S/slurmd.log")"
ok slurm_node_idle

PLAN=(networks/mpc3-paper.json networks/too-small-nps8.json --vary stroke_mm=2:20:3
      --vary free_radius_mm=100:150:10)
run design "${PLAN[@]}" --json
cp "$OUT" "$TMP/whole.json"
# The array job (3 tasks) and the merge, from the source folder (the inputs' paths are relative).
ids=$(cd "$SRC" && PIPECLIMB="$BIN" SBATCH_ARGS="--chdir=$SRC --output=$TMP/job-%A_%a.out" \
  timeout 60 bash scripts/slurm/submit-design.sh 3 "$TMP/results" "$TMP/merged" "${PLAN[@]}") ||
  { fail slurm_submit "$ids"; finish; }
ok slurm_submit
done_=0
for _ in $(seq 1 240); do
  [ -z "$(squeue -h 2>/dev/null)" ] && { done_=1; break; }
  sleep 0.5
done
if [ "$done_" = 1 ]; then ok slurm_jobs_finished
else fail slurm_jobs_finished "still queued after 120 s: $(squeue 2>&1 | tr '\n' ' ')"; fi
n=$(ls "$TMP/results"/shard-*-of-3.jsonl 2>/dev/null | wc -l)
if [ "$n" -eq 3 ]; then ok slurm_three_shards
else fail slurm_three_shards "$n results files; $(cat "$TMP"/job-*.out 2>/dev/null | head -5 | tr '\n' ' ')"; fi
if cmp -s "$TMP/merged/design.json" "$TMP/whole.json"; then ok slurm_merge_equals_whole
else fail slurm_merge_equals_whole "$(ls "$TMP/merged" 2>&1 | tr '\n' ' '); $(cat "$TMP"/job-*.out 2>/dev/null | tail -3 | tr '\n' ' ')"; fi
if [ -s "$TMP/merged/index.html" ] && [ -s "$TMP/merged/charts/feasible_stroke_mm_free_radius_mm.png" ]; then
  ok slurm_merge_page
else fail slurm_merge_page "no page or chart in the merge's folder"; fi
finish
