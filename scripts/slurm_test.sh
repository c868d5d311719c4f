#!/usr/bin/env bash
# End-to-end test of examples/slurm/ on a private one-node SLURM cluster on localhost: starts
# munged, slurmctld and slurmd with a generated configuration in a temporary folder, submits
# the sweep job array and its merge with examples/slurm/submit.sh, and checks that the merged
# CSV equals the same sweep computed by one process.
# Usage: scripts/slurm_test.sh BUILD_DIR   (BUILD_DIR holds the `hopper` binary)
# Exit: 0 pass, 1 failure, 77 skipped (not root, SLURM/munge not installed, daemons do not come
# up), 2 usage. Needs root because slurmd launches jobs and the daemons run as SlurmUser=root;
# Debian packages: slurm-wlm munge. Every wait is bounded (whole run well under 5 minutes).
# It touches nothing outside its temporary folder: its own munge key and socket (a munged
# already running on the default socket is left alone), its own ports, and it stops only the
# daemons it started.
set -euo pipefail

skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*" >&2; exit 1; }

[ $# -eq 1 ] || { echo "usage: $0 BUILD_DIR" >&2; exit 2; }
src=$(cd "$(dirname "$0")/.." && pwd)
[ -x "$1/hopper" ] || fail "no executable $1/hopper"
hopper=$(cd "$1" && pwd)/hopper

# The daemons live in /usr/sbin, which a non-login root shell (or ctest) may not have on PATH.
export PATH=$PATH:/usr/sbin:/sbin
[ "$(id -u)" -eq 0 ] || skip "needs root (starts munged, slurmctld, slurmd as root)"
for cmd in munged munge slurmctld slurmd sbatch squeue sinfo scontrol scancel; do
  command -v "$cmd" >/dev/null || skip "$cmd not installed (apt-get install slurm-wlm munge)"
done

# Nothing from a surrounding SLURM job or user setup may leak into our clients (e.g. running
# under a real cluster's allocation sets SLURM_JOB_ID, SBATCH_PARTITION, SLURM_CONF...).
for v in $(compgen -e); do
  case $v in SLURM_* | SBATCH_* | SALLOC_* | SRUN_* | SQUEUE_* | SINFO_* | SCANCEL_*) unset "$v" ;; esac
done

tmp=$(mktemp -d "${TMPDIR:-/tmp}/hopper-slurm-test.XXXXXX")
# munged refuses a socket in a folder without execute permission for all (mktemp gives 0700).
chmod 711 "$tmp"
daemons=()   # pids of the daemons started here, in start order
job_ids=()   # the array and merge job ids, cancelled by cleanup if still queued

# Sends TERM, waits up to 10 s, then KILL. Bash reaps its background children, so kill -0
# fails once the daemon has exited.
stop_pid() {
  local pid=$1 i
  kill -TERM "$pid" 2>/dev/null || return 0
  for ((i = 0; i < 50; i++)); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.2; done
  echo "slurm_test: pid $pid ignored TERM for 10 s, killing it" >&2
  kill -KILL "$pid" 2>/dev/null || true
}
cleanup() {
  local rc=$? i
  trap - EXIT INT TERM
  # Jobs still queued or running (failure or timeout): cancel them first, so that no
  # slurmstepd and no hopper outlive the slurmd that launched them.
  if [ ${#job_ids[@]} -gt 0 ] && [ ${#daemons[@]} -gt 0 ]; then
    scancel "${job_ids[@]}" 2>/dev/null || true
    for ((i = 0; i < 25; i++)); do
      [ -z "$(squeue -h -j "${job_ids[0]},${job_ids[1]}" -o %i 2>/dev/null)" ] && break
      sleep 0.2
    done
  fi
  for ((i = ${#daemons[@]} - 1; i >= 0; i--)); do stop_pid "${daemons[i]}"; done
  rm -rf "$tmp"
  exit "$rc"
}
trap cleanup EXIT
# Ctrl-C or a TERM (e.g. from ctest) runs cleanup too, via the EXIT trap. (ctest's TIMEOUT
# sends KILL, which no trap sees: hence every wait below is bounded well under that timeout.)
trap 'exit 130' INT
trap 'exit 143' TERM

# Prints the last lines of every daemon log, for a skip or failure message: the log file, or
# the daemon's own stdout/stderr when it died before opening its log.
show_logs() {
  local d f
  for d in munged slurmctld slurmd; do
    f=$tmp/$d.log
    [ -s "$f" ] || f=$tmp/$d.out
    [ -s "$f" ] || continue
    echo "--- tail of $f"; tail -n 12 "$f"
  done
}
# alive PID NAME: skip (the environment cannot run SLURM) when a daemon died during start-up.
alive() { kill -0 "$1" 2>/dev/null || { show_logs; skip "$2 exited during start-up (logs above)"; }; }

# A port nobody listens on: slurmctld/slurmd of a real installation (6817/6818) or of another
# run of this test may be up. Bash's /dev/tcp connect succeeds only if something listens.
port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
ctld_port=""
for p in $(seq 16817 2 16897); do
  if port_free "$p" && port_free $((p + 1)); then ctld_port=$p; break; fi
done
[ -n "$ctld_port" ] || skip "no free port pair in 16817-16898"
slurmd_port=$((ctld_port + 1))

# --- munged: own key, socket, pid, log and seed files, so a system munged (if any) is not
# touched and no /etc/munge/munge.key is needed. -F keeps it in the foreground: $! is its pid.
dd if=/dev/urandom of="$tmp/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge.key"
sock=$tmp/munge.socket
munged -F -S "$sock" --key-file="$tmp/munge.key" --log-file="$tmp/munged.log" \
  --pid-file="$tmp/munged.pid" --seed-file="$tmp/munged.seed" >"$tmp/munged.out" 2>&1 &
daemons+=($!)
for ((i = 0; ; i++)); do
  munge -S "$sock" -n >/dev/null 2>&1 && break
  alive "${daemons[0]}" munged
  [ $i -lt 50 ] || { show_logs; skip "munged not answering on $sock after 10 s"; }
  sleep 0.2
done

# --- slurm.conf: one node (this host, all its CPUs), one partition, no accounting, no cgroups
# (proctrack/linuxproc, task/none work in containers), everything under $tmp.
node=$(hostname -s)
cat >"$tmp/slurm.conf" <<EOF
ClusterName=hoppertest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
# Keep finished jobs visible to scontrol for the whole test (default 300 s).
MinJobAge=900
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=1000 State=UNKNOWN
PartitionName=debug Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
mkdir -p "$tmp/state" "$tmp/spool"
export SLURM_CONF=$tmp/slurm.conf   # for sinfo, squeue, sbatch, scontrol, scancel

# -D: foreground, so $! is the daemon's pid; -i: ignore (absent) state files.
slurmctld -D -i -f "$SLURM_CONF" >"$tmp/slurmctld.out" 2>&1 &
daemons+=($!)
slurmd -D -f "$SLURM_CONF" >"$tmp/slurmd.out" 2>&1 &
daemons+=($!)
state=""
for ((i = 0; ; i++)); do
  state=$(sinfo -h -n "$node" -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  alive "${daemons[1]}" slurmctld
  alive "${daemons[2]}" slurmd
  [ $i -lt 60 ] || { show_logs; skip "node $node not idle after 30 s (sinfo state: '${state:-none}')"; }
  sleep 0.5
done
echo "slurm_test: cluster up (node $node idle, ports $ctld_port/$slurmd_port, after $((SECONDS)) s)"

# --- the workflow as documented, in a scratch folder
work=$tmp/work
mkdir -p "$work"
cd "$work"
ids=$(HOPPER=$hopper SHARDS=$work/shards OUT=$work/sweep.csv "$src/examples/slurm/submit.sh")
read -r array_id merge_id <<<"$ids"
if [ -z "${array_id:-}" ] || [ -z "${merge_id:-}" ]; then
  fail "submit.sh printed '$ids', expected two job ids"
fi
job_ids=("$array_id" "$merge_id")
echo "slurm_test: submitted array $array_id, merge $merge_id"

# Without accounting there is no sacct: poll squeue until neither job is queued or running.
deadline=$((SECONDS + 180))
while :; do
  left=$(squeue -h -j "$array_id,$merge_id" -o %i) || fail "squeue failed (is slurmctld still up?)"
  [ -z "$left" ] && break
  [ $SECONDS -lt $deadline ] || { squeue; show_logs; fail "jobs still queued after 180 s"; }
  sleep 1
done

# Every array task and the merge must have COMPLETED with exit code 0 (scontrol still knows
# finished jobs for MinJobAge seconds). One line per job with -o.
report=$(scontrol -o show job "$array_id"; scontrol -o show job "$merge_id")
bad=$(grep -v 'JobState=COMPLETED .*ExitCode=0:0' <<<"$report" || true)
if [ -n "$bad" ] || [ "$(grep -c 'ArrayTaskId=' <<<"$report")" -ne 4 ]; then
  while read -r line; do   # one line per job: id, array task, state, reason, exit code
    grep -o '^JobId=[0-9]*\|ArrayTaskId=[^ ]*\|JobState=[^ ]*\|Reason=[^ ]*\|ExitCode=[^ ]*' <<<"$line" | paste -sd' '
  done <<<"$report" >&2
  for f in "$work"/shards/*.out; do
    [ -f "$f" ] || continue
    echo "--- $f"; tail -n 20 "$f"
  done >&2
  show_logs >&2
  fail "a job of the workflow did not complete (states above)"
fi
[ -s "$work/sweep.csv" ] || fail "the merge job completed but wrote no $work/sweep.csv"

# --- the same sweep in one process (one thread: the other core is left to the second shard
# of a concurrent run, and results do not depend on the thread count). Must match the grid in
# examples/slurm/sweep_array.sbatch.
mkdir -p "$tmp/one"
"$hopper" sweep --grid Fmax=1500:3000:32 --fl hill --fv hill --out "$tmp/one/one.csv" -q --threads 1 >/dev/null

# Same configuration? The manifests' "sweep" field is the fingerprint of the configuration
# (grid, model, controller, ...); hopper merge keeps it. A mismatch means this file and
# sweep_array.sbatch no longer run the same grid.
fingerprint() { sed -n 's/^  "sweep": "\([0-9a-f]*\)".*/\1/p' "$1"; }
fp_merged=$(fingerprint "$work/sweep.json")
fp_one=$(fingerprint "$tmp/one/one.json")
if [ -z "$fp_merged" ] || [ "$fp_merged" != "$fp_one" ]; then
  fail "sweep fingerprints differ (merged '$fp_merged', one process '$fp_one'): the grid here must match examples/slurm/sweep_array.sbatch"
fi

# The CSVs carry no header comment (first line: the column names, then data only), so they
# compare byte for byte. The manifests are not compared beyond the fingerprint: they hold
# wall-clock times, timestamps, the scheduler and, for the merge, the list of shards, which
# legitimately differ.
if ! cmp "$work/sweep.csv" "$tmp/one/one.csv"; then
  diff "$work/sweep.csv" "$tmp/one/one.csv" | head -n 20 >&2 || true
  fail "merged SLURM sweep differs from the one-process sweep (same grid as sweep_array.sbatch?)"
fi
echo "PASS: SLURM array ($array_id, 4 shards) + merge ($merge_id) == one-process sweep" \
  "($(($(wc -l <"$work/sweep.csv") - 1)) rows, ${SECONDS} s)"
