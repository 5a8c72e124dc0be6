#!/usr/bin/env bash
# Submits a study to Slurm as a job array, one task per shard
# (scripts/slurm_study.sh); see docs/running-large-studies.md.
#
#   scripts/slurm_submit.sh --shards N [--tasks LIST] [sbatch options]... \
#       -- <inputs>... [-- <h2hev study options>]
#
#   --shards N    the shard count of the study (the same in every submission)
#   --tasks LIST  the array tasks to submit (default 1-N); e.g. --tasks 3 or
#                 --tasks 2,5-7 re-runs those shards, which resume
#   any other option before the first -- goes to sbatch (e.g. --partition=x,
#   --cpus-per-task=4, --mem=8G, --time=4:00:00, --parsable) and wins over
#   the #SBATCH settings of slurm_study.sh
#
# Environment: H2HEV_BIN (default target/release/h2hev), SHARDS_DIR (shards),
# LOG_DIR (logs). The log of task i of job J is $LOG_DIR/h2hev-study-J_i.out;
# Slurm opens it before the task starts, so this script creates LOG_DIR
# first. Tasks run in the current folder: relative inputs are relative to it.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
usage="usage: scripts/slurm_submit.sh --shards N [--tasks LIST] [sbatch options]... -- <inputs>... [-- <h2hev study options>]"
die() { echo "slurm_submit.sh: $*" >&2; exit 2; }

shards=""
tasks=""
sbatch_opts=()
while (($#)) && [[ $1 != -- ]]; do
    case "$1" in
        --shards) shards="${2:-}"; shift 2 || die "$usage" ;;
        --shards=*) shards="${1#*=}"; shift ;;
        --tasks) tasks="${2:-}"; shift 2 || die "$usage" ;;
        --tasks=*) tasks="${1#*=}"; shift ;;
        -a | --array | --array=*) die "give the tasks with --tasks LIST (the shard count with --shards N)" ;;
        -o | --output | --output=*) die "the log is \$LOG_DIR/h2hev-study-%A_%a.out; set LOG_DIR to move it" ;;
        *) sbatch_opts+=("$1"); shift ;;
    esac
done
(($#)) || die "no -- before the inputs; $usage"
shift
(($#)) && [[ $1 != -- ]] || die "no inputs; $usage"
[[ $shards =~ ^[1-9][0-9]*$ ]] || die "--shards must be a positive integer, not '$shards'; $usage"
tasks="${tasks:-1-$shards}"

command -v sbatch >/dev/null || die "sbatch not found; run this on a Slurm submit host"
bin="${H2HEV_BIN:-target/release/h2hev}"
[[ -x $bin ]] || die "no executable h2hev at $bin; build it (cargo build --release) or set H2HEV_BIN"
logs="${LOG_DIR:-logs}"
out="${SHARDS_DIR:-shards}"
mkdir -p "$logs" "$out"
H2HEV_BIN="$(realpath "$bin")"
SHARDS_DIR="$(realpath "$out")"
export H2HEV_BIN SHARDS_DIR

sbatch --array="$tasks" \
    --output="$(realpath "$logs")/h2hev-study-%A_%a.out" \
    --export=ALL \
    "${sbatch_opts[@]}" \
    "$here/slurm_study.sh" "$shards" "$@"
