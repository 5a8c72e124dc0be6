#!/usr/bin/env bash
# Reproduce the choice of cycles/urban_monaco.csv (see cycles/PROVENANCE.md):
# generate 50 Monaco missions with seed 1, apply the urban rule
# (`h2hev paper --select-urban`), and compare the picked mission with the
# committed file. With --write, the committed file is replaced by the pick.
#
#   bash scripts/select_urban.sh [--write]
#
# Needs the SUMO environment (bash scripts/setup.sh) and a binary built with
# `cargo build --release --features sumo`. The committed file comes from the
# generator of commit 07c1ba6: run this in a checkout of that commit (see
# "Generator version" in cycles/PROVENANCE.md); the block generator of later
# commits gives other missions for the same seed.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

write=0
[[ "${1:-}" == "--write" ]] && write=1
bin="${H2HEV_BIN:-target/release/h2hev}"
[[ -x "$bin" ]] || { echo "select_urban.sh: $bin not found; run cargo build --release --features sumo" >&2; exit 1; }
# shellcheck disable=SC1091
source .venv/sumo-env.sh

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$bin" cycles generate --network monaco --missions 50 --seed 1 --out "$tmp/missions" >&2
id="$("$bin" paper --select-urban "$tmp/missions/index.csv")"
if [[ $write -eq 1 ]]; then
    cp "$tmp/missions/$id.csv" cycles/urban_monaco.csv
    echo "select_urban.sh: wrote cycles/urban_monaco.csv from $id"
elif cmp -s "$tmp/missions/$id.csv" cycles/urban_monaco.csv; then
    echo "select_urban.sh: ok: the rule picks $id, identical to cycles/urban_monaco.csv"
else
    echo "select_urban.sh: the rule picks $id, which differs from cycles/urban_monaco.csv" >&2
    exit 1
fi
