#!/usr/bin/env bash
# One task of a Slurm job array: shard $SLURM_ARRAY_TASK_ID of <shards> of a
# study. Submit it with scripts/slurm_submit.sh, which creates the log folder
# before sbatch opens the log and passes the shard count; see
# docs/running-large-studies.md.
#
#   sbatch --array=LIST scripts/slurm_study.sh <shards> <inputs>... [-- <h2hev study options>]
#
# The shard count is an argument, not SLURM_ARRAY_TASK_COUNT, so that a
# single task re-submitted with --array=3 is still shard 3 of <shards>.
# Every task must be given the same inputs and options. --threads comes from
# --cpus-per-task. The task resumes its shard folder (--resume), so a re-run
# continues where the last run stopped, without losing or duplicating a row.
# Exit code 1: some missions failed (listed in $SHARDS_DIR/<i>/failures.csv);
# 2: the task itself failed.
#
# Environment: H2HEV_BIN (default target/release/h2hev), SHARDS_DIR (shards).
#
# Settings of every task; an option on the sbatch (or slurm_submit.sh)
# command line wins over these:
#SBATCH --job-name=h2hev-study
#SBATCH --cpus-per-task=8
#SBATCH --mem=4G
#SBATCH --time=02:00:00
#SBATCH --open-mode=append
#SBATCH --requeue
set -euo pipefail

usage="usage: sbatch --array=LIST scripts/slurm_study.sh <shards> <inputs>... [-- <h2hev study options>]"
die() { echo "slurm_study.sh: $*" >&2; exit 2; }

(($# >= 2)) || die "$usage"
shards="$1"
shift
inputs=()
while (($#)) && [[ $1 != -- ]]; do
    inputs+=("$1")
    shift
done
(($#)) && shift
opts=("$@")
((${#inputs[@]})) || die "no inputs; $usage"
[[ $shards =~ ^[1-9][0-9]*$ ]] || die "the shard count must be a positive integer, not '$shards'"
id="${SLURM_ARRAY_TASK_ID:-}"
[[ -n $id ]] || die "not a job-array task; submit with scripts/slurm_submit.sh or sbatch --array=LIST"
((id >= 1 && id <= shards)) || die "array task $id is not one of the shards 1-$shards"

bin="${H2HEV_BIN:-target/release/h2hev}"
out="${SHARDS_DIR:-shards}"
[[ -x $bin ]] || die "no executable h2hev at $bin (set H2HEV_BIN)"
mkdir -p "$out"
echo "slurm_study.sh: job ${SLURM_ARRAY_JOB_ID:-?}, task $id: shard $id/$shards on $(hostname) at $(date -u +%FT%TZ)"
exec "$bin" study "${inputs[@]}" "${opts[@]}" \
    --shard "$id/$shards" \
    --threads "${SLURM_CPUS_PER_TASK:-0}" \
    --out "$out/$id" --resume
