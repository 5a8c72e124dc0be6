"""Cycles in the module: every format the command line reads, arrays, and
the errors of bad input."""

import math
import warnings

import numpy as np
import pytest

import h2hev
from helpers import CYCLES, FIXTURES, REL_TOL, assert_close, cli_json

FILES = [
    (CYCLES / "mountain_climb.csv", "h2hev", {}),
    (FIXTURES / "fastsim" / "hwfet.csv", "fastsim2", {}),
    (FIXTURES / "fastsim" / "us06_city_1.csv", "fastsim3", {}),
    (FIXTURES / "fcd" / "hill.fcd.xml", "sumo_fcd", {"vehicle_id": "car1"}),
    (FIXTURES / "timeline" / "nefz_kmh.csv", "timeline", {}),
]


@pytest.mark.parametrize("path,fmt,opts", FILES, ids=[f[1] for f in FILES])
def test_every_format_reads_as_the_cli_reads_it(path, fmt, opts):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        c = h2hev.read_cycle(path, **opts)
    args = ["--vehicle-id", opts["vehicle_id"]] if opts else []
    want = cli_json("mission", path, *args)
    assert c.format == fmt
    assert c.name == want["mission"]
    assert math.isclose(c.duration_s, want["duration_s"], rel_tol=REL_TOL)
    assert math.isclose(c.distance_m, want["distance_m"], rel_tol=REL_TOL)
    assert len(c) == len(c.time_s) == len(c.speed_mps)
    assert c.time_s.dtype == np.float64


def test_a_cycle_file_keeps_its_columns_and_metadata():
    c = h2hev.read_cycle(CYCLES / "mountain_climb.csv")
    text = (CYCLES / "mountain_climb.csv").read_text().splitlines()
    rows = [line.split(",") for line in text if line and not line.startswith("#")][1:]
    assert len(c) == len(rows)
    assert c.altitude_m is not None and c.grade_pct is None
    assert c.altitude_m[-1] == pytest.approx(float(rows[-1][2]), rel=REL_TOL)
    first_key = text[0].lstrip("# ").split(":")[0]
    assert first_key in c.metadata


def test_unread_columns_are_warnings():
    with pytest.warns(UserWarning, match="cycRoadType"):
        c = h2hev.read_cycle(FIXTURES / "fastsim" / "hwfet.csv")
    assert any("cycRoadType" in w for w in c.warnings)


def test_arrays_give_the_cycle_of_the_file():
    c = h2hev.read_cycle(CYCLES / "mountain_climb.csv")
    a = h2hev.Cycle.from_arrays(list(c.time_s), c.speed_mps, altitude_m=c.altitude_m,
                                name="climb")
    assert (a.name, a.format, len(a)) == ("climb", None, len(c))
    assert a.distance_m == pytest.approx(c.distance_m, rel=REL_TOL)
    assert h2hev.simulate(a)["h2_g"] == pytest.approx(h2hev.simulate(c)["h2_g"], rel=REL_TOL)


def test_a_grade_column_is_read_as_the_cli_reads_it_from_a_file(tmp_path):
    t = np.arange(0.0, 121.0)
    v = np.minimum(t, 15.0)
    g = np.where(t < 60, 4.0, -2.0)
    path = tmp_path / "hill.csv"
    path.write_text("time_s,speed_mps,grade_pct\n"
                    + "".join(f"{a},{b},{c}\n" for a, b, c in zip(t, v, g)))
    got = h2hev.simulate(h2hev.Cycle.from_arrays(t, v, grade_pct=g, name="hill"))
    assert_close(got, cli_json("simulate", path))
    flat = h2hev.simulate(h2hev.Cycle.from_arrays(t, v))
    assert got["h2_g"] > flat["h2_g"]


def test_a_missing_file_is_file_not_found_naming_it():
    with pytest.raises(FileNotFoundError, match="no_such_cycle.csv"):
        h2hev.read_cycle("no_such_cycle.csv")


def test_a_malformed_file_is_a_value_error_with_the_library_message():
    path = FIXTURES / "malformed" / "nan_speed.csv"
    with pytest.raises(ValueError, match=r"nan_speed\.csv.*line"):
        h2hev.read_cycle(path)


def test_bad_arrays_are_value_errors_naming_the_sample():
    t = np.arange(0.0, 10.0)
    v = np.full_like(t, 10.0)
    v[4] = -3.0
    with pytest.raises(ValueError, match="sample"):
        h2hev.Cycle.from_arrays(t, v)
    with pytest.raises(ValueError, match="altitude_m.*grade_pct|grade_pct.*altitude_m"):
        h2hev.Cycle.from_arrays(t, np.abs(v), altitude_m=t, grade_pct=t)
    with pytest.raises(ValueError, match="speed_mps"):
        h2hev.Cycle.from_arrays(t, v[:5])
