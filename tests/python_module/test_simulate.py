"""`h2hev.simulate` against `h2hev simulate --json`."""

import threading
import time

import numpy as np
import pytest

import h2hev
from helpers import CYCLES, FIXTURES, REL_TOL, assert_close, cli, cli_json


@pytest.mark.parametrize("name", ["wltc_class3b", "mountain_climb", "real_driving"])
def test_simulate_gives_the_numbers_of_the_cli(name):
    path = CYCLES / f"{name}.csv"
    got = h2hev.simulate(path)
    assert_close(got, cli_json("simulate", path))
    assert got["arch"] == "base"


def test_the_trace_is_the_cli_trace_and_sums_to_the_totals(tmp_path):
    path = CYCLES / "wltc_class3b.csv"
    got = h2hev.simulate(h2hev.read_cycle(path))
    trace = got["trace"]
    cli("simulate", path, "--trace", tmp_path / "trace.csv")
    want = np.genfromtxt(tmp_path / "trace.csv", delimiter=",", names=True)
    assert list(trace) == list(want.dtype.names)
    assert all(len(col) == len(want) for col in trace.values())
    for column in want.dtype.names:
        np.testing.assert_allclose(trace[column], want[column], rtol=REL_TOL, atol=1e-12,
                                   err_msg=column)
    assert trace["gear"].dtype == np.int64
    dt_s = 1.0  # missions run at 1 Hz
    assert np.sum(trace["h2_gps"]) * dt_s == pytest.approx(got["h2_g"], rel=REL_TOL)


def test_a_vehicle_file_and_the_paper_convention_are_those_of_the_cli(tmp_path):
    toml = h2hev.vehicle_toml()
    assert "[masses]" in toml
    vehicle = tmp_path / "heavy.toml"
    vehicle.write_text(toml.replace("base_kg = 1300.0", "base_kg = 1600.0", 1))
    assert vehicle.read_text() != toml, "the default file has no `base_kg = 1300.0`"
    path = CYCLES / "mountain_climb.csv"
    got = h2hev.simulate(path, vehicle=vehicle, convention="paper")
    assert_close(got, cli_json("simulate", path, "--vehicle", vehicle, "--convention", "paper"))
    assert got["h2_g"] > h2hev.simulate(path)["h2_g"]


def test_vehicle_and_convention_errors_name_the_file_and_the_key(tmp_path):
    bad = FIXTURES / "malformed" / "drag_area_1e308.toml"
    with pytest.raises(ValueError, match="drag_area_1e308.toml"):
        h2hev.simulate(CYCLES / "highway.csv", vehicle=bad)
    with pytest.raises(FileNotFoundError, match="absent.toml"):
        h2hev.simulate(CYCLES / "highway.csv", vehicle=tmp_path / "absent.toml")
    with pytest.raises(ValueError, match="convention='fast'.*fair"):
        h2hev.simulate(CYCLES / "highway.csv", convention="fast")


def test_long_computations_release_the_gil():
    """While `front` runs in a thread, this thread keeps running: its
    longest pause is far shorter than the computation. The worker repeats
    the front (about 1 s each here) until 1.5 s have passed, so the
    computation is long enough to tell on a machine of any speed."""
    cycle = h2hev.read_cycle(CYCLES / "real_driving.csv")
    done = threading.Event()

    def work():
        start = time.perf_counter()
        while time.perf_counter() - start < 1.5:
            h2hev.front(cycle, soc_step=0.005, torque_steps=16, speed_steps=8, split_steps=4)
        done.set()

    worker = threading.Thread(target=work)
    t0 = last = time.perf_counter()
    longest = 0.0
    worker.start()
    while not done.is_set():
        now = time.perf_counter()
        longest, last = max(longest, now - last), now
        time.sleep(0.001)
    worker.join()
    wall = time.perf_counter() - t0
    assert longest < 0.25 * wall, f"this thread stopped for {longest:.2f} s of {wall:.2f} s"
