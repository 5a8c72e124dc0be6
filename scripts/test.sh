#!/usr/bin/env bash
# All tests of h2hev: formatting, lints, the Python bridge tests (real SUMO),
# the Rust tests (unit, integration, CLI; with the `sumo` feature they run
# libsumo for real) and the tests of the Python module against the binary.
# Installs what it needs (the pinned venv with SUMO and the module).
# Then a small seeded run of scripts/cities.sh (scripts/test_cities.sh).
# With H2HEV_TEST_SLURM=1 also a sharded study on a real one-node Slurm
# (scripts/test_slurm.sh; installs slurm-wlm and munge when missing).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

step() { printf '\n==> %s\n' "$*"; }

command -v cargo >/dev/null || { echo "test.sh: cargo not found; install Rust (rustup) first" >&2; exit 1; }

step "Python environment with the pinned SUMO and the Python module (scripts/setup.sh)"
bash scripts/setup.sh
# shellcheck disable=SC1091
source .venv/sumo-env.sh

step "cargo fmt --check (the crate and the Python module's crate)"
cargo fmt --all --check

step "cargo clippy (default features and --features sumo)"
cargo clippy --all-targets -- -D warnings
cargo clippy --all-targets --features sumo -- -D warnings
cargo clippy -p h2hev-py --all-targets -- -D warnings

step "Python bridge tests"
.venv/bin/python -m unittest discover -s tests/python -v

step "cargo test --release --features sumo"
cargo test --release --features sumo

step "Python module tests (against target/release/h2hev; runs examples/python_quickstart.py)"
H2HEV_BIN=target/release/h2hev .venv/bin/python -m pytest -p no:cacheprovider tests/python_module

step "The study across cities, small and seeded (scripts/test_cities.sh)"
H2HEV_BIN=target/release/h2hev bash scripts/test_cities.sh

if [[ ${H2HEV_TEST_SLURM:-0} == 1 ]]; then
    step "Slurm: a sharded study on a one-node cluster (scripts/test_slurm.sh)"
    H2HEV_BIN=target/release/h2hev bash scripts/test_slurm.sh
fi
