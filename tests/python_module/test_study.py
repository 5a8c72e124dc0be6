"""`h2hev.study` against `h2hev study`: the same missions.csv."""

import csv
import math
import shutil

import numpy as np
import pytest

import h2hev
from helpers import COARSE, CYCLES, REL_TOL, cli, cli_grid

MISSIONS = ["monaco-s1-m00001", "monaco-s1-m00005", "monaco-s1-m00006"]


@pytest.fixture
def folder(tmp_path):
    """Three Monaco missions in a folder of their own."""
    src = tmp_path / "cycles"
    src.mkdir()
    for m in MISSIONS:
        shutil.copy(CYCLES / "monaco_urban" / f"{m}.csv", src)
    return src


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_a_study_gives_the_missions_csv_of_the_cli(folder, tmp_path):
    got = h2hev.study(folder, tmp_path / "module", arch="parallel,mixed", **COARSE)
    cli("study", folder, "--out", tmp_path / "cli", "--arch", "parallel,mixed", *cli_grid(COARSE))
    want = read_csv(tmp_path / "cli" / "missions.csv")
    rows = got["rows"]
    assert list(rows) == list(want[0])
    assert all(len(col) == len(want) == 2 * len(MISSIONS) for col in rows.values())
    for i, w in enumerate(want):
        for key, text in w.items():
            value = rows[key][i]
            if isinstance(value, (bool, np.bool_)):
                assert value == (text == "true"), f"row {i} {key}"
            elif isinstance(value, (float, np.floating)):
                assert math.isclose(value, float(text), rel_tol=REL_TOL, abs_tol=1e-12), \
                    f"row {i} {key}: module {value}, CLI {text}"
            else:
                assert str(value) == text, f"row {i} {key}"
    assert got["failures"] == []
    assert (got["selected"], got["evaluated"], got["skipped"]) == (3, 3, 0)
    assert read_csv(got["missions_csv"]) == read_csv(tmp_path / "module" / "missions.csv")


def test_a_resumed_study_skips_what_is_done_and_a_bad_mission_is_a_failure(folder, tmp_path):
    out = tmp_path / "study"
    h2hev.study([folder / f"{MISSIONS[0]}.csv"], out, arch="parallel", **COARSE)
    bad = folder / "broken.csv"
    bad.write_text("time_s,speed_kmh\n0,0\n1,900\n2,0\n")
    got = h2hev.study(folder, out, arch="parallel", resume=True, **COARSE)
    assert (got["selected"], got["skipped"], got["evaluated"]) == (4, 1, 2)
    assert [f["mission_id"] for f in got["failures"]] == ["broken"]
    assert "900" in got["failures"][0]["reason"]
    assert list(got["rows"]["mission_id"]) == MISSIONS


def test_study_errors_raise(folder, tmp_path):
    with pytest.raises(FileNotFoundError, match="nowhere"):
        h2hev.study(tmp_path / "nowhere", tmp_path / "out")
    h2hev.study(folder / f"{MISSIONS[0]}.csv", tmp_path / "out", arch="parallel", **COARSE)
    with pytest.raises(ValueError, match="already holds results"):
        h2hev.study(folder, tmp_path / "out", arch="parallel", **COARSE)
    with pytest.raises(ValueError, match="shard: "):
        h2hev.study(folder, tmp_path / "other", shard="3/2")
