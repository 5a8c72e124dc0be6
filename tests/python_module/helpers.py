"""What the tests of the Python module share: the repository, the h2hev
binary whose numbers the module must reproduce, a coarse grid and the
comparison of module results with the binary's JSON.

Run: .venv/bin/python -m pytest tests/python_module (after scripts/setup.sh
installed the module and `cargo build --release` built the binary; set
H2HEV_BIN to test against another binary).
"""

import json
import math
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
CYCLES = REPO / "cycles"
FIXTURES = REPO / "tests" / "fixtures"

# Coarse DP and control grid: fast; the numbers are not the point, their
# agreement with the command line is. Same keys as `front`'s **grid.
COARSE = {"soc_step": 0.01, "torque_steps": 10, "speed_steps": 6, "split_steps": 3, "points": 5}

# The module and the binary run the same library code on the same input
# (built apart, with and without the `sumo` feature) and JSON round-trips
# an f64 exactly; 1e-9 relative leaves room for a compiler's different
# rounding while any real disagreement fails.
REL_TOL = 1e-9
ABS_TOL = 1e-12


def cli_grid(grid: dict) -> list:
    """The command-line options of a grid dict."""
    return [a for k, v in grid.items() for a in (f"--{k.replace('_', '-')}", str(v))]


def binary() -> Path:
    path = Path(os.environ.get("H2HEV_BIN", REPO / "target" / "release" / "h2hev"))
    if not path.is_file():
        pytest.fail(f"{path}: no h2hev binary; run `cargo build --release` or set H2HEV_BIN")
    return path


def cli(*args) -> str:
    """Runs the binary from the repository root; its standard output."""
    run = subprocess.run([str(binary()), *map(str, args)], cwd=REPO, capture_output=True, text=True)
    if run.returncode != 0:
        pytest.fail(f"h2hev {' '.join(map(str, args))} exited {run.returncode}: {run.stderr}")
    return run.stdout


def cli_json(*args):
    """The parsed `--json` output of a command."""
    return json.loads(cli(*args, "--json"))


def assert_close(got, want, where="result", skip=("wall_s", "schema_version")):
    """`got` (module: dicts, lists, numpy arrays) equals `want` (parsed JSON):
    numbers within REL_TOL (ABS_TOL near 0), everything else exactly; keys of
    `want` but those in `skip` must be in `got`."""
    if hasattr(got, "tolist"):
        got = got.tolist()
    if isinstance(want, dict):
        assert isinstance(got, dict), f"{where}: {got!r} is not a dict"
        for key, value in want.items():
            if key not in skip:
                assert key in got, f"{where}: no key {key!r}"
                assert_close(got[key], value, f"{where}.{key}", skip)
    elif isinstance(want, list):
        assert len(got) == len(want), f"{where}: {len(got)} values, the CLI has {len(want)}"
        for i, (g, w) in enumerate(zip(got, want)):
            assert_close(g, w, f"{where}[{i}]", skip)
    elif isinstance(want, float) or (isinstance(want, int) and not isinstance(want, bool)
                                     and isinstance(got, float)):
        assert math.isclose(got, want, rel_tol=REL_TOL, abs_tol=ABS_TOL), \
            f"{where}: module {got!r}, CLI {want!r}"
    else:
        assert got == want, f"{where}: module {got!r}, CLI {want!r}"
