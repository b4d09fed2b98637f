#!/usr/bin/env bash
# A real single-node Slurm cluster in this machine (or container), running the example map
# sharded 4 ways as a job array (issue 15):
#   1. installs Slurm and munge from the distribution's packages (slurm-wlm) when `sbatch` is
#      missing (as root, or through sudo; tests/slurm/install.sh, which tests/run.sh starts in
#      the background while cargo compiles);
#   2. writes a single-node slurm.conf for this host in a temporary directory
#      (proctrack/linuxproc, task/none, no cgroups, no accounting: runs unprivileged in a
#      container), starts munged (unless one runs already), slurmctld and slurmd;
#   3. `freeplay shard examples/a1-envelope.json --shards 4`, `sbatch submit.sbatch`, waits for
#      the array with squeue, `freeplay merge`, and compares the merged directory byte for byte
#      with one `freeplay run` of the same scenario;
#   4. deletes one shard's output (a killed task): the merge must name it and refuse;
#      `freeplay shard --only-missing` must re-create just that shard, which is re-run alone
#      with `sbatch --array=K`, and the merge must then be identical again;
#   5. always stops the daemons it started, by their pid files (trap), and removes its files.
# Prints the wall times of the single run (1 and 2 threads), the 4-task array and the merge.
# Usage: bash tests/slurm/run.sh   (from anywhere; builds the release freeplay as the test
#        command does, if needed)
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$repo"

as_root=()
if [ "$(id -u)" -ne 0 ]; then as_root=(sudo); fi
bash tests/slurm/install.sh

# The program as `cargo test --release --workspace` (tests/run.sh) builds it: nothing to compile
# after that command. `cargo build --workspace` would unify features without the
# dev-dependencies and compile every workspace crate once more (docs/testing.md).
# shellcheck source=tests/cargo-test-targets.sh
source tests/cargo-test-targets.sh
cargo test "${cargo_test_targets[@]}" --no-run -q
freeplay="${CARGO_TARGET_DIR:-$repo/target}/release/freeplay"
test -x "$freeplay"
scenario="$repo/examples/a1-envelope.json"

work="$(mktemp -d "${TMPDIR:-/tmp}/freeplay-slurm.XXXXXX")"
chmod 755 "$work"
started_munged=""
stop() {
    # The daemons this script started, by their pid files; then its files.
    for pid_file in "$work/slurmd.pid" "$work/slurmctld.pid" $started_munged; do
        if [ -s "$pid_file" ]; then
            pid="$(cat "$pid_file")"
            "${as_root[@]}" kill "$pid" 2>/dev/null || true
            for _ in $(seq 50); do
                kill -0 "$pid" 2>/dev/null || break
                sleep 0.1
            done
        fi
    done
    if [ -z "${KEEP_SLURM_TEST:-}" ]; then
        "${as_root[@]}" rm -rf "$work"
    else
        echo "slurm test: kept $work"
    fi
}
trap stop EXIT

# munged as the munge user (the package created /etc/munge/munge.key), unless one runs.
if ! (munge -n | unmunge) >/dev/null 2>&1; then
    "${as_root[@]}" mkdir -p /run/munge /var/log/munge /var/lib/munge
    "${as_root[@]}" chown munge:munge /run/munge /var/log/munge /var/lib/munge
    "${as_root[@]}" runuser -u munge -- munged --pid-file=/run/munge/munged.pid 2>/dev/null \
        || "${as_root[@]}" runuser -u munge -- munged
    started_munged=/run/munge/munged.pid
    for _ in $(seq 50); do (munge -n | unmunge) >/dev/null 2>&1 && break; sleep 0.1; done
fi

host="$(hostname -s)"
cpus="$(nproc)"
mkdir -p "$work/state" "$work/spool"
cat > "$work/slurm.conf" <<CONF
ClusterName=freeplay-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
SlurmctldPort=16817
SlurmdPort=16818
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
"${as_root[@]}" env SLURM_CONF="$SLURM_CONF" slurmctld -f "$SLURM_CONF"
"${as_root[@]}" env SLURM_CONF="$SLURM_CONF" slurmd -f "$SLURM_CONF"
for _ in $(seq 100); do
    state="$(sinfo -h -o %T 2>/dev/null || true)"
    [ "$state" = "idle" ] && break
    sleep 0.2
done
if [ "$state" != "idle" ]; then
    echo "slurm test: the node did not come up (state '$state'); slurmctld log:" >&2
    tail -20 "$work/slurmctld.log" >&2 || true
    tail -20 "$work/slurmd.log" >&2 || true
    exit 1
fi
echo "slurm test: single-node cluster up ($host, $cpus CPUs)"

now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", b - a }'; }

# Waits until job $1 has left the queue (at most 10 minutes).
wait_job() {
    for _ in $(seq 3000); do
        if [ -z "$(squeue -h -j "$1" 2>/dev/null)" ]; then return 0; fi
        sleep 0.2
    done
    echo "slurm test: job $1 did not finish" >&2
    squeue >&2 || true
    return 1
}

# One run of the whole scenario: serial and with 2 threads (the reference).
t0="$(now)"
RAYON_NUM_THREADS=1 "$freeplay" run "$scenario" --out "$work/single-1" --quiet
t1="$(now)"
RAYON_NUM_THREADS=2 "$freeplay" run "$scenario" --out "$work/single" --quiet
t2="$(now)"
diff -r "$work/single-1" "$work/single" >/dev/null \
    || { echo "slurm test: 1 and 2 threads differ" >&2; exit 1; }

shards="$work/shards"
"$freeplay" shard "$scenario" --shards 4 --out "$shards" --cpus-per-task 1 --quiet
grep -q '^#SBATCH --array=0-3$' "$shards/submit.sbatch"
t3="$(now)"
job="$(cd "$shards" && sbatch --parsable submit.sbatch)"
wait_job "$job"
t4="$(now)"
for k in 0 1 2 3; do
    test -s "$shards/shard-$k/results.json" \
        || { echo "slurm test: task $k wrote no results; its log:" >&2; cat "$shards/shard-$k.log" >&2; exit 1; }
done
"$freeplay" merge "$shards" --out "$work/merged" --quiet
t5="$(now)"
diff -r "$work/single" "$work/merged" \
    || { echo "slurm test: the merged output differs from one run" >&2; exit 1; }
echo "slurm test: 4-task array merged, byte for byte the single run"

# A killed task: its output is gone. The merge names it and writes nothing.
rm -rf "$shards/shard-2"
if "$freeplay" merge "$shards" --out "$work/merged-2" 2>"$work/merge.err"; then
    echo "slurm test: a merge with a missing shard succeeded" >&2; exit 1
fi
grep -q 'shard-2: no shard-2/results.json' "$work/merge.err" \
    || { echo "slurm test: the merge did not name shard-2:" >&2; cat "$work/merge.err" >&2; exit 1; }
if grep -q 'shard-[013]:' "$work/merge.err"; then
    echo "slurm test: the merge blamed a complete shard" >&2; exit 1
fi
test ! -e "$work/merged-2"
missing="$("$freeplay" shard "$scenario" --shards 4 --out "$shards" --only-missing --quiet)"
[ "$missing" = "2" ] || { echo "slurm test: --only-missing gave '$missing', not 2" >&2; exit 1; }
job2="$(cd "$shards" && sbatch --parsable --array="$missing" submit.sbatch)"
wait_job "$job2"
"$freeplay" merge "$shards" --out "$work/merged-2" --quiet
diff -r "$work/single" "$work/merged-2" \
    || { echo "slurm test: the merge after re-running shard 2 differs" >&2; exit 1; }
echo "slurm test: missing shard 2 named, re-created and re-run alone; merge identical"

echo "slurm test: wall times for examples/a1-envelope.json on $cpus cores:"
echo "  freeplay run, RAYON_NUM_THREADS=1: $(elapsed "$t0" "$t1") s"
echo "  freeplay run, RAYON_NUM_THREADS=2: $(elapsed "$t1" "$t2") s"
echo "  4 Slurm array tasks (sbatch to the end of the job): $(elapsed "$t3" "$t4") s"
echo "  freeplay merge: $(elapsed "$t4" "$t5") s"
echo "slurm test: passed"
