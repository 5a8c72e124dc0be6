#!/usr/bin/env bash
# A sharded study on a real Slurm: a one-node cluster on 127.0.0.1 in a
# temporary folder (munged, slurmctld and slurmd started here and stopped at
# the end), 12 missions of cycles/monaco_urban as a 4-task array through
# scripts/slurm_submit.sh, task 2 cancelled (scancel) after its first mission
# and re-submitted alone (--tasks 2), the shards merged by `h2hev table` and
# compared byte for byte with a single-process run. Installs the Debian
# packages slurm-wlm and munge when they are missing (needs root and apt-get).
#
# Environment: H2HEV_BIN (default: build target/release/h2hev),
# H2HEV_SLURM_PORT (slurmctld port, default 16817; slurmd uses the next one).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
repo="$(pwd)"

say() { printf 'test_slurm.sh [%3ds]: %s\n' "$SECONDS" "$*"; }
die() { echo "test_slurm.sh: FAILED: $*" >&2; exit 1; }

# What the study runs: 12 seeded SUMO missions of Monaco (15-30 min each),
# the mixed hybrid on a coarse grid.
all_cycles=("$repo"/cycles/monaco_urban/monaco-s1-m*.csv)
inputs=("${all_cycles[@]:0:12}")
((${#inputs[@]} == 12)) || die "expected 12 cycles in cycles/monaco_urban"
study_opts=(--arch mixed --soc-step 0.005 --points 6)
shards=4
cancelled=2

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null ||
    ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
    [[ $(id -u) == 0 ]] && command -v apt-get >/dev/null ||
        die "Slurm is not installed; install the Debian packages slurm-wlm and munge (as root)"
    say "installing slurm-wlm and munge"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null
fi

if [[ -z ${H2HEV_BIN:-} ]]; then
    say "cargo build --release"
    cargo build --release --quiet
    H2HEV_BIN="$repo/target/release/h2hev"
fi
H2HEV_BIN="$(realpath "$H2HEV_BIN")"
[[ -x $H2HEV_BIN ]] || die "no executable h2hev at $H2HEV_BIN"

work="$(mktemp -d /tmp/h2hev-slurm.XXXXXX)"
pids=()
jobs_submitted=()
cleanup() {
    local rc=$?
    set +e
    if ((${#jobs_submitted[@]})) && [[ -n ${SLURM_CONF:-} ]]; then
        scancel "${jobs_submitted[@]}" 2>/dev/null
        for _ in $(seq 50); do
            [[ -z $(squeue -h -j "$(IFS=,; echo "${jobs_submitted[*]}")" 2>/dev/null) ]] && break
            sleep 0.2
        done
    fi
    for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
        kill "${pids[i]}" 2>/dev/null
        wait "${pids[i]}" 2>/dev/null
    done
    if ((rc == 0)); then
        rm -rf "$work"
    else
        echo "test_slurm.sh: the daemon and task logs are in $work" >&2
    fi
    exit "$rc"
}
trap cleanup EXIT

# --- the cluster -----------------------------------------------------------
port="${H2HEV_SLURM_PORT:-16817}"
node="$(uname -n | cut -d. -f1)"
mkdir -p "$work"/{munge,state,spool,run}
chmod 700 "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
munged --foreground --force \
    --key-file="$work/munge/munge.key" \
    --socket="$work/munge/munge.socket" \
    --pid-file="$work/munge/munged.pid" \
    --seed-file="$work/munge/munged.seed" \
    --log-file="$work/munge/munged.log" &>"$work/munge/munged.out" &
pids+=($!)

export SLURM_CONF="$work/slurm.conf"
cat >"$SLURM_CONF" <<EOF
ClusterName=h2hevtest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge/munge.socket
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/run/slurmctld.pid
SlurmdPidFile=$work/run/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
KillWait=5
MinJobAge=600
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=1000 State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
for _ in $(seq 50); do [[ -S $work/munge/munge.socket ]] && break; sleep 0.1; done
[[ -S $work/munge/munge.socket ]] || die "munged did not start (see $work/munge/munged.log)"
slurmctld -D -c -f "$SLURM_CONF" &>"$work/slurmctld.out" &
pids+=($!)
slurmd -D -f "$SLURM_CONF" &>"$work/slurmd.out" &
pids+=($!)
for _ in $(seq 100); do
    [[ $(sinfo -h -o %t 2>/dev/null) == idle ]] && break
    sleep 0.3
done
[[ $(sinfo -h -o %t 2>/dev/null) == idle ]] || die "the node did not come up (see $work/slurmctld.log, $work/slurmd.log)"
say "one-node cluster up: $node, $(nproc) CPUs, slurmctld port $port"

# --- the study as a job array ----------------------------------------------
cd "$work"
submit() {
    LOG_DIR=logs SHARDS_DIR=shards H2HEV_BIN="$H2HEV_BIN" \
        bash "$repo/scripts/slurm_submit.sh" --shards "$shards" "$@" \
        --parsable --cpus-per-task=1 --mem=200M --time=10:00 \
        -- "${inputs[@]}" -- "${study_opts[@]}"
}
state() { squeue -h -j "$1" -o %T 2>/dev/null; }
wait_gone() {
    for _ in $(seq 1200); do
        [[ -z $(squeue -h -j "$1" 2>/dev/null) ]] && return 0
        sleep 0.5
    done
    die "job $1 did not finish within 10 min"
}
exit_code() { scontrol show job "$1" | sed -n 's/.*ExitCode=\([0-9:]*\).*/\1/p'; }
job_state() { scontrol show job "$1" | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p'; }

job="$(submit)"
jobs_submitted+=("$job")
say "submitted job $job: array 1-$shards"
rows="shards/$cancelled/rows"
count_rows() { if [[ -d $rows ]]; then find "$rows" -name '*.csv' | wc -l; else echo 0; fi; }
per_task=$(((${#inputs[@]} + shards - 1) / shards))
for _ in $(seq 1200); do
    n=$(count_rows)
    [[ $(state "${job}_$cancelled") == RUNNING ]] && ((n >= 1)) && break
    sleep 0.1
done
n=$(count_rows)
((n >= 1 && n < per_task)) && [[ $(state "${job}_$cancelled") == RUNNING ]] ||
    die "task $cancelled was not caught mid-run ($n of $per_task missions done)"
scancel "${job}_$cancelled"
say "cancelled task $cancelled after $n of its $per_task missions"
wait_gone "$job"
n=$(count_rows)
[[ $(job_state "${job}_$cancelled") == CANCELLED ]] || die "task $cancelled is $(job_state "${job}_$cancelled"), not CANCELLED"
for i in $(seq "$shards"); do
    ((i == cancelled)) && continue
    [[ $(exit_code "${job}_$i") == 0:0 ]] || die "task $i ended with $(exit_code "${job}_$i") (see $work/logs)"
    [[ -s logs/h2hev-study-${job}_$i.out ]] || die "no log of task $i in logs/"
done
[[ ! -e shards/$cancelled/missions.csv ]] || die "the cancelled task wrote missions.csv"
say "tasks done; shard $cancelled is unfinished"

if "$H2HEV_BIN" table shards/* >/dev/null 2>table.err; then
    die "h2hev table merged a set with an unfinished shard"
fi
grep -q "shards/$cancelled is unfinished" table.err || die "unexpected refusal: $(cat table.err)"

again="$(submit --tasks "$cancelled")"
jobs_submitted+=("$again")
say "re-submitted task $cancelled as job $again"
wait_gone "$again"
[[ $(exit_code "${again}_$cancelled") == 0:0 ]] || die "the re-submitted task ended with $(exit_code "${again}_$cancelled")"
grep -q "$((per_task - n)) missions to evaluate, $n done before" "logs/h2hev-study-${again}_$cancelled.out" ||
    die "the re-submitted task did not resume its shard (see logs/h2hev-study-${again}_$cancelled.out)"
say "task $cancelled resumed and finished ($((per_task - n)) missions evaluated, $n kept)"

# --- merged shards against one process -------------------------------------
"$H2HEV_BIN" table shards/* --format csv --merged merged.csv >sharded.csv
"$H2HEV_BIN" study "${inputs[@]}" "${study_opts[@]}" --out single 2>single.log
"$H2HEV_BIN" table single --format csv >single.csv
say "single-process study done"
cmp merged.csv single/missions.csv || die "merged rows differ from the single-process missions.csv"
cmp sharded.csv single.csv || die "the table of the shards differs from the single-process table"
say "merged table of $shards shards = single-process table ($(($(wc -l <merged.csv) - 1)) rows, byte for byte)"
say "passed"
