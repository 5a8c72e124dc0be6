"""examples/python_quickstart.py runs and prints what README.md shows."""

import subprocess
import sys

from helpers import REPO, cli

MARKER = "<!-- output of: .venv/bin/python examples/python_quickstart.py -->"


def readme_block():
    lines = (REPO / "README.md").read_text().splitlines()
    start = lines.index(MARKER) + 2
    end = lines.index("```", start)
    return lines[start:end]


def test_the_quickstart_prints_the_readme_block_and_the_cli_numbers():
    run = subprocess.run([sys.executable, str(REPO / "examples" / "python_quickstart.py")],
                         cwd=REPO, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    printed = run.stdout.splitlines()
    assert printed == readme_block()
    # The base line is the one of `h2hev simulate`.
    base = cli("simulate", "cycles/wltc_class3b.csv").strip().split(" s: ", 1)[1]
    assert printed[1] == f"base: {base}"
