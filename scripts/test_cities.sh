#!/usr/bin/env bash
# A small, seeded run of scripts/cities.sh (two cities, two missions each, a
# coarse grid) into a temporary folder, and checks of what it writes: the
# per-city tables, the analysis, the realism comparison and the report.
#
#   H2HEV_BIN=target/release/h2hev bash scripts/test_cities.sh
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "test_cities.sh: $*" >&2; exit 1; }

MISSIONS=2 CITIES="monaco berlin" SEED=1 OUT="$out/cities" \
    GRID="--soc-step 0.01 --torque-steps 10 --speed-steps 6 --split-steps 3 --points 6" \
    bash scripts/cities.sh

r="$out/cities"
for f in README.md timing.txt realism.csv realism.txt monaco/stats.md berlin/stats.md \
    analysis/analysis.md analysis/kpi_stats.csv analysis/regression.csv analysis/figures/kpi_dh2.png; do
    [ -s "$r/$f" ] || fail "$r/$f is missing or empty"
done
for city in monaco berlin; do
    rows=$(($(wc -l < "$r/$city/study/missions.csv") - 1))
    [ "$rows" -eq 2 ] || fail "$city: expected 2 mission rows in missions.csv, found $rows"
    grep -q "^## $city: statistics" "$r/README.md" || fail "README.md has no statistics of $city"
    grep -q "$city/cycles" "$r/realism.txt" || fail "realism.txt does not compare $city"
done
grep -q '^| monaco *| mixed *| ΔH2 ' "$r/analysis/analysis.md" || fail "analysis.md has no ΔH2 row of monaco"
grep -q 'CITIES="monaco berlin", MISSIONS=2' "$r/README.md" || fail "README.md does not state the run's settings"
if CITIES="paris" OUT="$out/bad" bash scripts/cities.sh 2> "$out/err"; then
    fail "CITIES=paris was accepted"
fi
grep -q "CITIES names 'paris'" "$out/err" || fail "CITIES=paris: unexpected message: $(cat "$out/err")"
echo "test_cities.sh: ok"
