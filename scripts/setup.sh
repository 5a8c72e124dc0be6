#!/usr/bin/env bash
# Create (or refresh) the project's Python environment with a pinned SUMO
# and the Python module `h2hev` (python/, built with maturin).
#
#   bash scripts/setup.sh        # creates <repo>/.venv, writes .venv/sumo-env.sh
#   bash scripts/setup.sh --sumo-only   # the same without the Python module
#   source .venv/sumo-env.sh     # exports SUMO_HOME, PROJ_LIB, PROJ_DATA, PATH
#
# Idempotent: stamp files hold the sha256 of scripts/requirements-sumo.txt,
# scripts/requirements-python.txt and of the module's wheel; when they match
# and the packages import, nothing is reinstalled (cargo rebuilds the module
# only when its sources changed).
set -euo pipefail

die() { echo "setup.sh: error: $*" >&2; exit 1; }

module=1
case "${1:-}" in
    "") ;;
    --sumo-only) module=0 ;;
    *) die "unknown argument '$1'; expected none or --sumo-only" ;;
esac

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
req="$repo_root/scripts/requirements-sumo.txt"
venv="$repo_root/.venv"
# A .venv that is a symlink (e.g. shared between git worktrees) is used under
# its real path, so the environment file it holds stays valid for every user.
if [[ -d "$venv" ]]; then venv="$(cd "$venv" && pwd -P)"; fi
stamp="$venv/.sumo-requirements.sha256"
envfile="$venv/sumo-env.sh"
python="${PYTHON:-python3}"

[[ -f "$req" ]] || die "missing $req"
command -v "$python" >/dev/null 2>&1 || die "'$python' not found; install Python >= 3.9 or set PYTHON=/path/to/python3"

if [[ ! -x "$venv/bin/python" ]]; then
    echo "setup.sh: creating $venv" >&2
    "$python" -m venv "$venv" || die "'$python -m venv' failed (on Debian: apt-get install python3-venv)"
fi

want_hash="$(sha256sum "$req" | cut -d' ' -f1)"
have_hash="$(cat "$stamp" 2>/dev/null || true)"

if [[ "$want_hash" != "$have_hash" ]] || ! "$venv/bin/python" -c "import sumo, libsumo, sumolib" >/dev/null 2>&1; then
    echo "setup.sh: installing pinned SUMO packages from $req (the eclipse-sumo wheel is ~150 MB)" >&2
    "$venv/bin/python" -m pip install --disable-pip-version-check -q -r "$req" \
        || die "pip install -r $req failed (is PyPI reachable?)"
    "$venv/bin/python" -c "import sumo, libsumo, sumolib" \
        || die "SUMO packages installed but do not import"
    echo "$want_hash" > "$stamp"
fi

# The eclipse-sumo wheel exposes its installation folder as sumo.SUMO_HOME.
sumo_home="$("$venv/bin/python" -c "import sumo; print(sumo.SUMO_HOME)")" \
    || die "cannot read sumo.SUMO_HOME from the eclipse-sumo package"
[[ -d "$sumo_home" ]] || die "SUMO_HOME '$sumo_home' reported by the package does not exist"
proj_dir="$sumo_home/data/proj"
[[ -d "$proj_dir" ]] || die "PROJ data folder '$proj_dir' not found in the eclipse-sumo package"
netconvert="$venv/bin/netconvert"
[[ -x "$netconvert" ]] || die "netconvert entry point missing at $netconvert"
# No `| head -n1` here: netconvert can die of SIGPIPE, which pipefail reports as a failure.
version="$("$netconvert" --version 2>/dev/null)" || die "netconvert does not run"
version="${version%%$'\n'*}"

env_text="$(cat <<EOF
# Written by scripts/setup.sh; source it to use the pinned SUMO.
export SUMO_HOME='$sumo_home'
export PROJ_LIB='$proj_dir'
export PROJ_DATA='$proj_dir'
export PATH='$venv/bin':"\$PATH"
EOF
)"
# Rewritten only when it changes (re-running setup.sh touches nothing).
if [[ "$(cat "$envfile" 2>/dev/null || true)" != "$env_text" ]]; then
    printf '%s\n' "$env_text" > "$envfile"
fi

if [[ $module == 0 ]]; then
    echo "setup.sh: ok: $version (--sumo-only: the Python module is not built)" >&2
    echo "setup.sh: environment file $envfile" >&2
    exit 0
fi

# The Python module `h2hev` (python/, pyo3): its pinned tools, then the
# module itself, built by maturin against this venv's Python. It has its own
# target folder: maturin sets PYO3_* variables that would otherwise make
# cargo rebuild pyo3 and the crate at every switch with `cargo test`.
pyreq="$repo_root/scripts/requirements-python.txt"
pystamp="$venv/.python-requirements.sha256"
[[ -f "$pyreq" ]] || die "missing $pyreq"
want_hash="$(sha256sum "$pyreq" | cut -d' ' -f1)"
have_hash="$(cat "$pystamp" 2>/dev/null || true)"
if [[ "$want_hash" != "$have_hash" ]] || ! "$venv/bin/python" -c "import maturin, numpy, pytest" >/dev/null 2>&1; then
    echo "setup.sh: installing the pinned module tools from $pyreq" >&2
    "$venv/bin/python" -m pip install --disable-pip-version-check -q -r "$pyreq" \
        || die "pip install -r $pyreq failed (is PyPI reachable?)"
    echo "$want_hash" > "$pystamp"
fi
command -v cargo >/dev/null 2>&1 || die "cargo not found; install Rust (rustup) to build the Python module"
wheels="$repo_root/target/python/wheels"
rm -f "$wheels"/h2hev-*.whl
CARGO_TARGET_DIR="$repo_root/target/python" "$venv/bin/maturin" build --release --locked \
    --manifest-path "$repo_root/python/Cargo.toml" --interpreter "$venv/bin/python" \
    --compatibility linux --strip --out "$wheels" \
    || die "building the Python module (maturin build) failed"
wheel="$(ls "$wheels"/h2hev-*.whl)"
# The wheel's bytes change at every packing; the library in it changes only
# when cargo rebuilt it.
modstamp="$venv/.h2hev-module.sha256"
want_hash="$(sha256sum "$repo_root/target/python/release/libh2hev_py.so" | cut -d' ' -f1)"
have_hash="$(cat "$modstamp" 2>/dev/null || true)"
if [[ "$want_hash" != "$have_hash" ]] || ! "$venv/bin/python" -c "import h2hev" >/dev/null 2>&1; then
    "$venv/bin/python" -m pip install --disable-pip-version-check -q --no-deps --force-reinstall "$wheel" \
        || die "pip install $wheel failed"
    "$venv/bin/python" -c "import h2hev" || die "the Python module h2hev installed but does not import"
    echo "$want_hash" > "$modstamp"
fi

echo "setup.sh: ok: $version" >&2
echo "setup.sh: Python module: $("$venv/bin/python" -c 'import h2hev; print("h2hev", h2hev.__version__, "from", h2hev.__file__)')" >&2
echo "setup.sh: environment file $envfile" >&2
cat "$envfile" | grep '^export'
