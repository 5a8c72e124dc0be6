"""Tests of scripts/sumo_bridge.py and the built networks, with the real SUMO.

Run: .venv/bin/python -m unittest discover -s tests/python -v
"""

import math
import struct
import sys
import tempfile
import unittest
from array import array
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "scripts"))

import net_grades  # noqa: E402
import srtm  # noqa: E402
import sumo_bridge  # noqa: E402
import sumo_driver  # noqa: E402
from sumo_trace import Trace  # noqa: E402

SEED = 7
MISSIONS = 3
DURATION_S = 4500.0


def run(seed: int) -> dict:
    """A short Monaco run with the test's standard request."""
    with tempfile.NamedTemporaryFile(suffix=".log") as log:
        return sumo_bridge.generate("monaco", seed, MISSIONS, demand=1.0,
                                    duration_s=DURATION_S, log_path=log.name)


def csv_files(result: dict) -> dict[str, bytes]:
    """Write the result's CSV files to a temp folder and return name -> bytes."""
    with tempfile.TemporaryDirectory() as tmp:
        sumo_bridge.write_outputs(Path(tmp), result)
        return {p.name: p.read_bytes() for p in sorted(Path(tmp).iterdir())}


class GeneratedMissions(unittest.TestCase):
    """Properties of missions generated on Monaco."""

    @classmethod
    def setUpClass(cls):
        cls.result = run(SEED)

    def test_requested_missions_complete(self):
        self.assertEqual(len(self.result["missions"]), MISSIONS)
        self.assertEqual(self.result["network"], "monaco")
        ids = [m["vehicle_id"] for m in self.result["missions"]]
        self.assertEqual(ids, sorted(ids))

    def test_arrays_are_double_buffers_of_equal_length(self):
        keys = ("time_s", "speed_mps", "x_m", "y_m", "altitude_m", "slope_deg", "distance_m")
        for m in self.result["missions"]:
            n = len(m["time_s"])
            for key in keys:
                self.assertIsInstance(m[key], array, key)
                self.assertEqual(m[key].typecode, "d", key)
                self.assertEqual(len(m[key]), n, key)

    def test_missions_are_long_and_have_altitude(self):
        for m in self.result["missions"]:
            self.assertGreaterEqual(m["time_s"][-1], 5 * 60, m["vehicle_id"])
            self.assertGreater(max(m["altitude_m"]) - min(m["altitude_m"]), 5.0, m["vehicle_id"])

    def test_start_and_end_at_standstill(self):
        for m in self.result["missions"]:
            self.assertLess(m["speed_mps"][0], 0.1, m["vehicle_id"])
            self.assertLess(m["speed_mps"][-1], 0.1, m["vehicle_id"])
            self.assertAlmostEqual(m["time_s"][0], 0.0, delta=1e-9)

    def test_braking_to_the_final_standstill_is_gradual(self):
        for m in self.result["missions"]:
            self.assertLess(m["speed_mps"][-2], 1.0, m["vehicle_id"])

    def test_no_kept_mission_brakes_harder_than_the_reader_accepts(self):
        self.assertIn("dropped_hard_braking", self.result)
        for m in self.result["missions"]:
            v = [float(f"{x:.4f}") for x in m["speed_mps"]]
            peak = max(abs(b - a) for a, b in zip(v, v[1:]))
            self.assertLessEqual(peak, sumo_bridge.MAX_ACCEL_MPS2, m["vehicle_id"])

    def test_integrated_speed_matches_distance(self):
        for m in self.result["missions"]:
            v = m["speed_mps"]
            integral = sum(0.5 * (a + b) for a, b in zip(v, v[1:]))  # trapezoid, 1 s steps
            self.assertLess(abs(integral - m["distance_m"][-1]), 0.01 * m["distance_m"][-1],
                            m["vehicle_id"])

    def test_same_seed_gives_identical_files(self):
        self.assertEqual(csv_files(self.result), csv_files(run(SEED)))

    def test_a_run_stopped_once_it_has_the_missions_gives_the_same_missions(self):
        # Fewer missions wanted: the block's run stops earlier, and the missions
        # it returns are the first ones of the longer run, to the bit.
        with tempfile.NamedTemporaryFile(suffix=".log") as log:
            fewer = sumo_bridge.generate("monaco", SEED, MISSIONS - 1, demand=1.0,
                                         duration_s=DURATION_S, log_path=log.name)
        self.assertEqual(len(fewer["missions"]), MISSIONS - 1)
        self.assertLessEqual(fewer["simulated_s"], self.result["simulated_s"])
        self.assertLess(fewer["simulated_s"], DURATION_S, "stopped before the time limit")
        head = dict(self.result, missions=self.result["missions"][:MISSIONS - 1])
        self.assertEqual(csv_files(fewer), csv_files(head))

    def test_other_seed_gives_other_files(self):
        self.assertNotEqual(csv_files(self.result), csv_files(run(SEED + 1)))

    def test_cycle_file_format(self):
        m = self.result["missions"][0]
        lines = sumo_bridge.cycle_text("monaco", SEED, m).splitlines()
        self.assertEqual(lines[0], "# source: sumo 1.28.0 libsumo")
        self.assertEqual(lines[1], "# network: monaco")
        self.assertEqual(lines[2], f"# seed: {SEED}")
        self.assertEqual(lines[3], f"# vehicle: {m['vehicle_id']}")
        self.assertEqual(lines[4], f"# route: {m['route']}")
        self.assertEqual(lines[5], "time_s,speed_mps,altitude_m,distance_m")
        self.assertEqual(len(lines), 6 + len(m["time_s"]))
        self.assertTrue(lines[6].startswith("0,0.0000,"))


class EarlyStop(unittest.TestCase):
    """RunState.have_needed: the settled missions with the lowest ids decide."""

    def state(self, needed: int) -> "sumo_bridge.RunState":
        trips = {f"m{n:05d}": None for n in (4, 0, 3, 1, 2)}
        return sumo_bridge.RunState(trips, needed=needed)

    def test_a_pending_low_id_holds_the_run_whatever_finished_after_it(self):
        s = self.state(2)
        s.finished |= {"m00001", "m00002", "m00003"}
        self.assertFalse(s.have_needed())
        s.finished.add("m00000")
        self.assertTrue(s.have_needed())
        self.assertEqual(s.prefix(), {"m00000", "m00001", "m00002", "m00003"})

    def test_teleported_and_harsh_missions_are_not_counted(self):
        s = self.state(2)
        s.finished |= {"m00000", "m00001", "m00002"}
        s.teleported.add("m00003")
        s.harsh |= {"m00000", "m00002"}
        self.assertFalse(s.have_needed())
        s.finished.add("m00004")
        self.assertTrue(s.have_needed())

    def test_the_result_of_a_stopped_run_counts_only_its_settled_prefix(self):
        s = self.state(1)
        s.traces = {v: Trace(0.0) for v in s.trips}
        s.trips = {v: sumo_bridge.Trip(v, ["e"], 0.0, 0.0, 1.0) for v in s.trips}
        s.finished |= {"m00000", "m00001", "m00004"}
        s.harsh.add("m00000")
        r = sumo_bridge.block_result(s, 10.0)
        self.assertEqual([m["vehicle_id"] for m in r.missions], ["m00001"])
        self.assertEqual((r.teleported, r.unfinished, r.hard_braking), (0, 0, 1))


class RequestValidation(unittest.TestCase):
    """Bad requests fail with ValueError before SUMO starts."""

    def test_missing_network_path_is_named(self):
        bad = "/nonexistent/folder/city.net.xml.gz"
        with self.assertRaises(ValueError) as ctx:
            sumo_bridge.generate(bad, 1, 3)
        self.assertIn(bad, str(ctx.exception))
        self.assertIn("monaco", str(ctx.exception))

    def test_unknown_network_name_lists_available(self):
        with self.assertRaises(ValueError) as ctx:
            sumo_bridge.generate("atlantis", 1, 3)
        self.assertIn("atlantis", str(ctx.exception))
        self.assertIn("berlin", str(ctx.exception))

    def test_impossible_demand(self):
        for demand in (0.0, -1.0, math.nan, math.inf, 1e6):
            with self.assertRaises(ValueError, msg=str(demand)):
                sumo_bridge.generate("monaco", 1, 3, demand=demand)

    def test_non_positive_missions(self):
        for missions in (0, -5):
            with self.assertRaises(ValueError):
                sumo_bridge.generate("monaco", 1, missions)


class Formatting(unittest.TestCase):
    """The small formatting helpers the Rust side mirrors."""

    def test_mission_id_sanitises(self):
        self.assertEqual(sumo_bridge.mission_id("monaco", 3, "m00001"), "monaco-s3-m00001")
        self.assertEqual(sumo_bridge.mission_id("n", 0, "a b/c#d.e-f"), "n-s0-a_b_c_d.e-f")

    def test_stops_count_transitions_into_standstill(self):
        self.assertEqual(sumo_bridge.count_stops([0, 0, 1, 2, 0.05, 0, 3, 0]), 2)
        self.assertEqual(sumo_bridge.count_stops([0, 0, 0]), 0)

    def test_peak_acceleration_uses_the_written_speeds(self):
        trace = sumo_bridge.Trace(depart_s=0.0)
        trace.time_s.extend([0, 1, 2, 3])
        trace.speed_mps.extend([10.0, 10.00004, 3.0, 0.0])
        self.assertAlmostEqual(sumo_bridge.peak_acceleration(trace), 7.0, delta=1e-12)
        trace.speed_mps[2] = 4.0000001
        self.assertAlmostEqual(sumo_bridge.peak_acceleration(trace), 6.0, delta=1e-12)
        self.assertEqual(sumo_bridge.peak_acceleration(sumo_bridge.Trace(depart_s=0.0)), 0.0)

    def test_index_row(self):
        m = {"vehicle_id": "m1", "time_s": array("d", [0, 1, 2, 3]),
             "speed_mps": array("d", [0, 2, 2, 0]), "altitude_m": array("d", [10, 11, 10.5, 12]),
             "distance_m": array("d", [0, 1, 3, 4])}
        self.assertEqual(sumo_bridge.index_row("monaco", 5, m), "monaco-s5-m1,monaco,5,3,4.000,2.500,1")


class NetworkGrades(unittest.TestCase):
    """The committed DEM networks meet the grade target."""

    def test_monaco_car_lane_p99_grade_at_most_15_percent(self):
        stats = net_grades.grade_stats(REPO / "sumo-networks" / "monaco" / "monaco.net.xml.gz")
        self.assertLessEqual(stats["p99"], 15.0, stats)
        self.assertGreater(stats["lane_km"], 50.0, stats)

    def test_andorra_car_lane_p99_grade_at_most_15_percent(self):
        stats = net_grades.grade_stats(REPO / "sumo-networks" / "andorra" / "andorra.net.xml.gz")
        self.assertLessEqual(stats["p99"], 15.0, stats)
        self.assertGreater(stats["lane_km"], 800.0, stats)

    def test_bayreuth_car_lane_p99_grade_at_most_15_percent(self):
        stats = net_grades.grade_stats(REPO / "sumo-networks" / "bayreuth" / "bayreuth.net.xml.gz")
        self.assertLessEqual(stats["p99"], 15.0, stats)
        self.assertGreater(stats["p50"], 0.5, stats)  # real relief, not flat
        self.assertGreater(stats["lane_km"], 300.0, stats)

    def test_berlin_is_flat(self):
        stats = net_grades.grade_stats(REPO / "sumo-networks" / "berlin" / "berlin.net.xml.gz")
        self.assertEqual(stats["max"], 0.0, stats)


class DriverOptions(unittest.TestCase):
    """scripts/sumo_driver.py: validation and the vType file."""

    def test_no_option_is_the_default_driver(self):
        self.assertTrue(sumo_driver.driver_of().is_default())
        self.assertEqual(sumo_bridge.extra_metadata("monaco", sumo_driver.driver_of()), [])

    def test_values_go_into_the_vtype_and_the_description_in_order(self):
        d = sumo_driver.driver_of("eidm", tau=1.2, accel=1.5)
        self.assertEqual(d.describe(), "carFollowModel=EIDM tau=1.2 accel=1.5")
        self.assertIn('<vType id="DEFAULT_VEHTYPE" vClass="passenger" carFollowModel="EIDM" '
                      'tau="1.2" accel="1.5"/>', d.vtype_xml())
        self.assertEqual(sumo_bridge.extra_metadata("berlin", d)[1],
                         ("driver", "carFollowModel=EIDM tau=1.2 accel=1.5"))
        self.assertEqual(sumo_bridge.extra_metadata("berlin", d)[0][0], "terrain")

    def test_bad_values_are_named(self):
        for kwargs, text in (({"car_following": "idm"}, "car_following 'idm'"),
                             ({"sigma": 1.5}, "sigma must be a number in [0, 1]"),
                             ({"tau": 0}, "tau must be a number in (0, 10]"),
                             ({"decel": float("nan")}, "decel must be"),
                             ({"car_following": "eidm", "sigma": 0.1}, "EIDM does not use it")):
            with self.assertRaises(ValueError) as ctx:
                sumo_driver.driver_of(**kwargs)
            self.assertIn(text, str(ctx.exception))


class VoidFill(unittest.TestCase):
    """scripts/srtm.py on a synthetic tile."""

    def test_voids_fill_from_the_rim_inwards_and_known_samples_stay(self):
        heights = array("h", [100] * (srtm.SAMPLES * srtm.SAMPLES))
        centre = 600 * srtm.SAMPLES + 600
        heights[centre - 1] = 400
        for i in (centre, centre + 1):
            heights[i] = srtm.VOID
        tile = srtm.Tile(42, 1, heights)
        self.assertEqual(tile.voids(), 2)
        self.assertEqual(srtm.fill_voids(tile), 1)
        self.assertEqual(tile.voids(), 0)
        # centre: 7 known neighbours (6 x 100 m, 400 m); centre + 1: 7 x 100 m.
        self.assertEqual(tile.heights[centre], round((6 * 100 + 400) / 7))
        self.assertEqual(tile.heights[centre + 1], 100)
        self.assertEqual(tile.heights[centre - 1], 400)

    def test_geotiff_holds_the_samples_row_by_row(self):
        heights = array("h", (i % 5000 - 600 for i in range(srtm.SAMPLES * srtm.SAMPLES)))
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "t.tif"
            srtm.write_geotiff(srtm.Tile(42, 1, heights), path)
            raw = path.read_bytes()
        self.assertEqual(raw[:4], b"II*\0")
        for i in (0, 1, srtm.SAMPLES, len(heights) - 1):
            self.assertEqual(struct.unpack_from("<h", raw, 8 + 2 * i)[0], heights[i])


if __name__ == "__main__":
    unittest.main()
