#!/usr/bin/env bash
# The main job of h2hev: generate Monaco missions with SUMO, evaluate the
# mixed H2-HEV's optimal H2-NOx trade-off on every one, write the tables and
# plots, reproduce the paper's study, and print the statistics table.
#
#   bash scripts/run.sh
#
# Outputs (safe to re-run: the script deletes results/monaco-200 first and
# overwrites results/paper):
#   results/monaco-200/cycles/       generated missions + index.csv (cycles are not committed)
#   results/monaco-200/study/        missions.csv, failures.csv, manifest.json (+ rows/, fronts/)
#   results/monaco-200/table.md      per-mission KPIs and statistics (Markdown)
#   results/monaco-200/stats.md      statistics only
#   results/monaco-200/plots/        KPI histograms and ΔH2 against mission features (SVG)
#   results/monaco-200/analysis/     `h2hev analyse`: bootstrap intervals, missions needed,
#                                    regressions on mission features, figures (SVG, PNG)
#   results/monaco-200/timing.txt    wall time of every step
#   results/paper/                   `h2hev paper`: README.md with tables and plots, before → after
#                                    against results/paper-landed (the report before calibration step 4)
#
# Knobs (environment variables):
#   MISSIONS=200       missions to generate
#   SEED=1             SUMO and demand seed
#   STUDY_ARCH=mixed   architectures of the study (mixed, series, parallel, a list, or all)
#   STUDY_GRID=""      extra grid options of the study (default: the converged default
#                      grid). "--points 12" thins out the fill points of the fronts:
#                      S★, S▲ and S⁻⁻ (each by its own root finding) and S■ stay
#                      unchanged.
#   THREADS=0          worker threads (0: one per core)
#
# Needs Rust (cargo) and Python >= 3.9 (for the pinned SUMO of scripts/setup.sh).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

MISSIONS="${MISSIONS:-200}"
SEED="${SEED:-1}"
STUDY_ARCH="${STUDY_ARCH:-mixed}"
STUDY_GRID="${STUDY_GRID:-}"
THREADS="${THREADS:-0}"
out="results/monaco-200"
bin="target/release/h2hev"

# shellcheck source=scripts/steps.sh
source scripts/steps.sh

step "Python environment with the pinned SUMO (scripts/setup.sh)"
bash scripts/setup.sh --sumo-only
# shellcheck disable=SC1091
source .venv/sumo-env.sh
done_step "setup"

step "cargo build --release --features sumo"
cargo build --release --features sumo
done_step "build"

rm -rf "$out"
mkdir -p "$out"

step "generate $MISSIONS monaco missions (seed $SEED)"
"$bin" cycles generate --network monaco --missions "$MISSIONS" --seed "$SEED" --out "$out/cycles"
done_step "generate $MISSIONS missions"

step "study ($STUDY_ARCH; grid: ${STUDY_GRID:-default})"
# Exit code 1 means some missions failed (listed in failures.csv; e.g. a SUMO
# trip with a deceleration beyond the cycle reader's 6 m/s² limit): the other
# rows are complete, so the job goes on and reports them at the end.
study_rc=0
# shellcheck disable=SC2086
"$bin" study "$out/cycles/index.csv" --out "$out/study" --arch "$STUDY_ARCH" \
    --threads "$THREADS" $STUDY_GRID || study_rc=$?
[[ $study_rc -le 1 ]] || { echo "run.sh: the study failed (exit code $study_rc)" >&2; exit "$study_rc"; }
done_step "study ($STUDY_ARCH)"

step "tables and plots"
"$bin" table "$out/study" --format md > "$out/table.md"
"$bin" table "$out/study" --format md --table stats > "$out/stats.md"
"$bin" table "$out/study" --format csv --table stats > "$out/stats.csv"
"$bin" plot study "$out/study" --out "$out/plots"
done_step "tables and plots"

step "analysis (h2hev analyse)"
"$bin" analyse "$out/study" --out "$out/analysis" > /dev/null
done_step "analysis"

step "the paper's study (h2hev paper)"
"$bin" paper --out results/paper --before results/paper-landed
done_step "paper"

{
    echo "scripts/run.sh on $(nproc) cores, $(date -u +%Y-%m-%dT%H:%M:%SZ)"
    timing_report
} | tee "$out/timing.txt" >&2

step "statistics of the $MISSIONS-mission study"
cat "$out/stats.md"
failed=$(($(wc -l < "$out/study/failures.csv") - 1))
if [[ $failed -gt 0 ]]; then
    echo "run.sh: $failed of $MISSIONS missions failed; see $out/study/failures.csv" >&2
fi
