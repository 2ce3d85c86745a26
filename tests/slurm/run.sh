#!/usr/bin/env bash
# The Slurm backend on a real Slurm: a one-node cluster on localhost (2 CPUs), the smoke sweep
# (sweeps/smoke.toml, 4 runs) submitted as a job array throttled to 2, each run's progress.csv
# (but for its wall-clock columns) and prediction tests compared with the same run made by the
# local backend, then the daemons stopped. Needs root (Debian/Ubuntu: installs slurm-wlm and
# munge with apt-get when missing). Prints the time of each phase.
#   bash tests/slurm/run.sh            # ARMGYM_BIN=… to use another binary; SLURM_TIMEOUT=600
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT=$PWD
BIN=${ARMGYM_BIN:-$ROOT/target/release/armgym}
TIMEOUT=${SLURM_TIMEOUT:-600}
now() { date +%s.%N; }
lap() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }
T0=$(now)
[ "$(id -u)" = 0 ] || { echo "tests/slurm/run.sh: needs root (daemons, /etc/slurm)" >&2; exit 2; }
[ -x "$BIN" ] || cargo build --release -p armgym
WORK=$(mktemp -d /tmp/armgym-slurm.XXXXXX)
STARTED=()
cleanup() {
  # Stop only the daemons this script started.
  if [ ${#STARTED[@]} -gt 0 ]; then
    scontrol shutdown >/dev/null 2>&1 || true
    sleep 1
    for pidfile in /run/slurmd.pid /run/slurmctld.pid /run/munge/munged.pid; do
      [ -f "$pidfile" ] && kill "$(cat "$pidfile")" 2>/dev/null || true
    done
  fi
}
trap cleanup EXIT

# 1. Packages.
T=$(now)
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get install -y -qq slurm-wlm munge >/dev/null 2>&1 || {
    apt-get update -qq >/dev/null && apt-get install -y -qq slurm-wlm munge >/dev/null
  }
fi
echo "install: $(lap "$T") s ($(slurmctld -V))"

# 2. A one-node cluster on this host.
T=$(now)
HOST=$(hostname -s)
getent hosts "$HOST" >/dev/null || echo "127.0.0.1 $HOST" >> /etc/hosts
mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm /run/munge /var/lib/munge /var/log/munge /etc/munge
cat > /etc/slurm/slurm.conf <<EOF
ClusterName=armgym
SlurmctldHost=$HOST
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$HOST CPUs=2 State=UNKNOWN
PartitionName=debug Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
if [ ! -s /etc/munge/munge.key ]; then
  dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key status=none
fi
chown -R munge:munge /etc/munge /run/munge /var/lib/munge /var/log/munge
chmod 400 /etc/munge/munge.key
pgrep -x munged >/dev/null || { runuser -u munge -- /usr/sbin/munged; STARTED+=(munged); }
pgrep -x slurmctld >/dev/null || { slurmctld; STARTED+=(slurmctld); }
pgrep -x slurmd >/dev/null || { slurmd; STARTED+=(slurmd); }
for _ in $(seq 60); do
  state=$(sinfo -h -o %T 2>/dev/null | head -1)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || { echo "the node did not come up (state: ${state:-none})" >&2; tail -5 /var/log/slurm/slurmd.log >&2; exit 1; }
echo "cluster up: $(lap "$T") s (node $HOST, 2 CPUs, started: ${STARTED[*]:-none})"

# 3. The smoke sweep, locally and on Slurm, into two folders.
sweep_file() { # $1 out folder, $2 file
  sed -e "s|\"../experiments/smoke_ur3_e1_td3.toml\"|\"$ROOT/experiments/smoke_ur3_e1_td3.toml\"|" \
      -e "s|^out = .*|out = \"$1\"|" sweeps/smoke.toml > "$2"
}
sweep_file "$WORK/local" "$WORK/local.toml"
sweep_file "$WORK/slurm" "$WORK/slurm.toml"
T=$(now)
"$BIN" sweep "$WORK/local.toml" 2>/dev/null | tail -1
echo "local backend (2 workers × 1 thread): $(lap "$T") s"
T=$(now)
"$BIN" sweep "$WORK/slurm.toml" --backend slurm
deadline=$(( $(date +%s) + TIMEOUT ))
while :; do
  status=$("$BIN" sweep "$WORK/slurm.toml" --status)
  if echo "$status" | grep -q "4 runs: done 4"; then break; fi
  if [ "$(date +%s)" -ge "$deadline" ]; then
    echo "timed out after ${TIMEOUT} s:" >&2; echo "$status" >&2; exit 1
  fi
  sleep 1
done
echo "slurm backend (array of 4, throttle 2): $(lap "$T") s"
echo "$status" | tail -3

# 4. Same runs, same numbers.
fail=0
for d in "$WORK"/local/*/*/seed*/; do
  d=${d%/}
  rel=${d#"$WORK/local/"}
  s="$WORK/slurm/$rel"
  [ -f "$s/summary.json" ] || { echo "MISSING on Slurm: $rel" >&2; fail=1; continue; }
  if ! diff <(cut -d, -f1,2,5- "$d/progress.csv") <(cut -d, -f1,2,5- "$s/progress.csv") >/dev/null; then
    echo "DIFFERENT progress.csv: $rel" >&2; fail=1
  fi
  for f in eval_prediction.txt eval_prediction_target.txt; do
    if ! diff <(grep -v run_dir "$d/$f" | sed 's/^| [^|]* |/|/') <(grep -v run_dir "$s/$f" | sed 's/^| [^|]* |/|/') >/dev/null; then
      echo "DIFFERENT $f: $rel" >&2; fail=1
    fi
  done
  echo "same: $rel ($(($(wc -l < "$d/progress.csv") - 1)) logged rows)"
done
ls "$WORK/slurm/slurm/logs" | sed 's/^/task log: /'
[ "$fail" = 0 ] || exit 1
echo "total: $(lap "$T0") s; work folder $WORK"
