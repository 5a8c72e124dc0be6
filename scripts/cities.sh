#!/usr/bin/env bash
# The study across cities: missions from four SUMO networks with elevation
# (Monaco: steep and dense; Andorra: mountain; Bayreuth: hilly town; Berlin:
# the flat reference), the optimal H2-NOx trade-off of the hybrids on every
# mission, and the statistics that say what decides it (h2hev analyse) and how
# realistic the SUMO cycles are against the recorded drives (cycles compare).
#
#   bash scripts/cities.sh
#
# Outputs (the script deletes $OUT first):
#   $OUT/<city>/cycles/    generated missions + index.csv (cycles are not committed)
#   $OUT/<city>/study/     missions.csv, failures.csv, manifest.json (+ rows/, fronts/)
#   $OUT/<city>/stats.md   `h2hev table` statistics of the city
#   $OUT/analysis/         `h2hev analyse` of the four studies: analysis.md, CSV, JSON, figures/
#   $OUT/realism.csv       `cycles compare` of the four sets against the recorded drives
#   $OUT/README.md         all of the above in one report, with $OUT/findings.md
#   $OUT/timing.txt        wall time of every step
#
# Knobs (environment variables):
#   MISSIONS=250       missions per city
#   CITIES="monaco andorra bayreuth berlin"   the cities, a subset of these four
#   SEED=1             SUMO and demand seed
#   ARCH=mixed         architectures of the studies
#   GRID=""            extra grid options of the studies (default: the converged grid)
#   OUT=results/cities the output folder
#   THREADS=0          worker threads (0: one per core)
#   H2HEV_BIN=""       a built binary to use instead of building target/release/h2hev
#
# Background traffic per city (--demand), kept where each network's SUMO run
# stays fast and uncongested (sumo-networks/README.md): Monaco 1, Andorra
# 0.05 (919 car-lane km), Bayreuth 0.2, Berlin 1.
#
# The driver model is the one the realism sweep in sumo-networks/README.md
# chose: EIDM with accel 1.2 m/s², decel 2.5 m/s², tau 1.5 s.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

MISSIONS="${MISSIONS:-250}"
SEED="${SEED:-1}"
ARCH="${ARCH:-mixed}"
GRID="${GRID:-}"
OUT="${OUT:-results/cities}"
THREADS="${THREADS:-0}"
bin="${H2HEV_BIN:-target/release/h2hev}"
declare -A demand=([monaco]=1 [andorra]=0.05 [bayreuth]=0.2 [berlin]=1)
read -r -a cities <<< "${CITIES:-monaco andorra bayreuth berlin}"
[ ${#cities[@]} -gt 0 ] || { echo "cities.sh: CITIES is empty; name at least one of: ${!demand[*]}" >&2; exit 2; }
for city in "${cities[@]}"; do
    [ -n "${demand[$city]:-}" ] || {
        echo "cities.sh: CITIES names '$city', which has no demand setting; expected a subset of: monaco andorra bayreuth berlin" >&2
        exit 2
    }
done
driver=(--car-following eidm --accel 1.2 --decel 2.5 --tau 1.5)

# shellcheck source=scripts/steps.sh
source scripts/steps.sh

step "Python environment and build"
bash scripts/setup.sh --sumo-only
# shellcheck disable=SC1091
source .venv/sumo-env.sh
[ -n "${H2HEV_BIN:-}" ] || cargo build --release --features sumo
done_step "setup and build"

if [ -f "$OUT/findings.md" ]; then
    findings=$(cat "$OUT/findings.md")
else
    findings=""
fi
rm -rf "$OUT"
mkdir -p "$OUT"
if [ -n "$findings" ]; then
    printf '%s\n' "$findings" > "$OUT/findings.md"
    echo "cities.sh: $OUT/findings.md was written for the previous run and is kept; check its numbers against the new tables" >&2
fi

for city in "${cities[@]}"; do
    step "$city: generate $MISSIONS missions (seed $SEED)"
    "$bin" cycles generate --network "$city" --missions "$MISSIONS" --seed "$SEED" \
        --demand "${demand[$city]}" "${driver[@]}" --out "$OUT/$city/cycles"
    done_step "$city: generate"
    step "$city: study ($ARCH)"
    # Exit code 1: some missions failed; they are listed in failures.csv.
    # shellcheck disable=SC2086
    "$bin" study "$OUT/$city/cycles/index.csv" --arch "$ARCH" --threads "$THREADS" \
        $GRID --out "$OUT/$city/study" || [ $? -eq 1 ]
    "$bin" table "$OUT/$city/study" --table stats > "$OUT/$city/stats.md"
    done_step "$city: study"
done

step "analyse the four studies"
labels=()
for city in "${cities[@]}"; do labels+=(--label "$city=$OUT/$city/study"); done
"$bin" analyse "${labels[@]}" --out "$OUT/analysis"
done_step "analyse"

step "realism of the cycles against the recorded drives"
sets=()
for city in "${cities[@]}"; do sets+=("$OUT/$city/cycles"); done
"$bin" cycles compare cycles/real_driving.csv cycles/real_driving_motorway.csv \
    "${sets[@]}" --out "$OUT/realism.csv" > "$OUT/realism.txt"
done_step "compare"

total=$(total_s)
timing_report > "$OUT/timing.txt"

{
    echo "# The study across cities"
    echo
    echo "Written by \`bash scripts/cities.sh\` (CITIES=\"${cities[*]}\", MISSIONS=$MISSIONS, SEED=$SEED, ARCH=$ARCH,"
    echo "GRID=\"$GRID\"; driver model EIDM, accel 1.2 m/s², decel 2.5 m/s², tau 1.5 s;"
    demands=()
    for city in "${cities[@]}"; do demands+=("$city ${demand[$city]}"); done
    echo "demand: $(IFS=,; echo "${demands[*]}" | sed 's/,/, /g'))."
    echo "Wall time $(printf '%.0f' "$total") s; per step in [timing.txt](timing.txt)."
    echo
    if [ -f "$OUT/findings.md" ]; then cat "$OUT/findings.md"; echo; fi
    echo "## Realism of the SUMO cycles against the recorded drives"
    echo
    echo '```'
    cat "$OUT/realism.txt"
    echo '```'
    echo
    for city in "${cities[@]}"; do
        echo "## $city: statistics"
        echo
        cat "$OUT/$city/stats.md"
        echo
    done
    echo "## Analysis (h2hev analyse)"
    echo
    sed 's#(figures/#(analysis/figures/#g' "$OUT/analysis/analysis.md"
} > "$OUT/README.md"
cat "$OUT/timing.txt"
