"""`h2hev.front` against `h2hev front --json`."""

import numpy as np
import pytest

import h2hev
from helpers import COARSE, CYCLES, assert_close, cli_grid, cli_json


def as_columns(points):
    """The CLI's list of points as columns."""
    return {k: [p[k] for p in points] for k in points[0]}


def assert_front(got, want):
    assert_close({k: v for k, v in got.items() if k != "points"},
                 {k: v for k, v in want.items() if k != "points"})
    assert_close(got["points"], as_columns(want["points"]))


def test_every_hybrid_on_a_coarse_grid_gives_the_fronts_of_the_cli():
    path = CYCLES / "wltc_class3b.csv"
    got = h2hev.front(path, "all", **COARSE)
    want = cli_json("front", path, "--arch", "all", *cli_grid(COARSE))
    assert [f["arch"] for f in got] == ["parallel", "series", "mixed"]
    for g, w in zip(got, want):
        assert_front(g, w)


def test_the_default_grid_is_the_cli_default_grid():
    path = CYCLES / "urban_monaco.csv"
    (got,) = h2hev.front(path, "parallel")
    assert_front(got, cli_json("front", path, "--arch", "parallel"))


def test_options_reach_the_solver_as_on_the_command_line():
    path = CYCLES / "mountain_climb.csv"
    grid = dict(COARSE, prune=False, final_soc_window=0.002)
    got = h2hev.front(h2hev.read_cycle(path), ["series", "mixed"], grade_window_m=60.0, **grid)
    want = cli_json("front", path, "--arch", "series,mixed", "--grade-window-m", "60",
                    "--no-prune", "--final-soc-window", "0.002", *cli_grid(COARSE))
    assert len(got) == len(want) == 2
    for g, w in zip(got, want):
        assert_front(g, w)


def test_points_are_arrays_of_one_length_with_the_front_marked():
    (f,) = h2hev.front(CYCLES / "highway.csv", "mixed", **COARSE)
    pts = f["points"]
    assert len({len(v) for v in pts.values()}) == 1
    assert pts["pareto"].dtype == np.bool_ and pts["pareto"].any()
    assert np.all(np.diff(pts["weight"]) > 0)
    on = pts["pareto"]
    assert np.all(np.diff(pts["nox_g"][on]) <= 0) and np.all(np.diff(pts["h2_g"][on]) >= 0)
    assert f["h2_star_g"] == pytest.approx(pts["h2_g"][0])


def test_bad_options_raise_with_the_reason():
    path = CYCLES / "highway.csv"
    with pytest.raises(ValueError, match="base vehicle has no front"):
        h2hev.front(path, "base")
    with pytest.raises(ValueError, match="unknown architecture `hybrid`"):
        h2hev.front(path, "mixed,hybrid")
    with pytest.raises(TypeError, match="soc_stp: unknown grid option.*soc_step=0.004"):
        h2hev.front(path, "mixed", soc_stp=0.01)
    with pytest.raises(ValueError, match="0.5"):
        h2hev.front(path, "mixed", soc_step=0.5)
    with pytest.raises(TypeError, match="torque_steps"):
        h2hev.front(path, "mixed", torque_steps="many")
