"""Tests of missions through given places (scripts/sumo_places.py, --from/--via/--to).

Run: .venv/bin/python -m unittest discover -s tests/python -v
The routing tests simulate Monaco with libsumo (a few seconds each).
"""

import math
import random
import sys
import tempfile
import unittest
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "scripts"))

import sumo_bridge  # noqa: E402
import sumo_places  # noqa: E402
from sumo_places import Place  # noqa: E402

# Monaco: Fontvieille, the Casino square, Port Hercule (lon, lat).
FONTVIEILLE = "7.4165,43.7305"
CASINO = "7.4275,43.7395"
PORT = "7.4232,43.7352"
MISSIONS = 2
DURATION_S = 3000.0


def run(seed: int, **places) -> dict:
    """A short Monaco run through the given places."""
    with tempfile.NamedTemporaryFile(suffix=".log") as log:
        return sumo_bridge.generate("monaco", seed, MISSIONS, demand=0.5, duration_s=DURATION_S,
                                    log_path=log.name, **places)


def place_edges(*texts: str) -> list[list[str]]:
    """The edges each place (radius 0) offers to routes on Monaco: nearest and opposite."""
    sumo = sumo_bridge.import_libsumo()
    net_file = REPO / "sumo-networks" / "monaco" / "monaco.net.xml.gz"
    sumo.start(["sumo", "-n", str(net_file), "--no-step-log", "--no-warnings"])
    try:
        net = sumo_bridge.road_net(sumo)
        index = sumo_places.place_index(sumo, {e: net.car_lane[e] for e in net.core_edges})
        plan = sumo_places.place_plan(None, ";".join(texts), None)
        router = sumo_places.PlaceRouter(sumo, index, plan, net.end_edges, net.core_edges,
                                         lambda a, b: sumo_bridge.find_route(sumo, a, b))
        return [router.layer(k + 1, p, "core", random.Random(0)) for k, p in enumerate(plan.via)]
    finally:
        sumo.close()


class Parsing(unittest.TestCase):
    """`LON,LAT[,RADIUS_M]` and `;`-separated lists."""

    def test_place_with_and_without_radius(self):
        self.assertEqual(sumo_places.parse_place("1.7194, 42.5402", "via"), Place(1.7194, 42.5402))
        self.assertEqual(sumo_places.parse_place("1.5,42.5,1000", "from"), Place(1.5, 42.5, 1000.0))
        self.assertEqual(Place(1.5, 42.5, 1000.0).text(), "1.5,42.5,1000")

    def test_list_keeps_order_and_repeats(self):
        got = sumo_places.parse_places("1.7,42.5;1.73,42.54;1.7,42.5", "via")
        self.assertEqual(got, [Place(1.7, 42.5), Place(1.73, 42.54), Place(1.7, 42.5)])

    def test_tuples_and_none(self):
        self.assertEqual(sumo_places.as_place((7.4, 43.7), "to"), Place(7.4, 43.7))
        self.assertEqual(sumo_places.as_places([(7.4, 43.7, 50)], "via"), [Place(7.4, 43.7, 50.0)])
        self.assertEqual(sumo_places.as_places(None, "via"), [])
        self.assertFalse(sumo_places.place_plan(None, [], None).given())

    def test_bad_places_name_the_option_and_value(self):
        for text, needle in (("1.5", "expected LON,LAT"), ("1.5,abc", "numbers"),
                             ("42.5,181", "latitude in [-90, 90]"), ("1,42,-5", "radius -5"),
                             ("1,42,nan", "finite"), ("1,42,1,2", "expected LON,LAT")):
            with self.assertRaises(ValueError, msg=text) as ctx:
                sumo_places.parse_place(text, "from")
            self.assertIn(f"from {text!r}", str(ctx.exception))
            self.assertIn(needle, str(ctx.exception))
        with self.assertRaises(ValueError) as ctx:
            sumo_places.parse_places("1,42;;2,43", "via")
        self.assertIn("empty place", str(ctx.exception))

    def test_bad_place_fails_before_the_simulation(self):
        with self.assertRaises(ValueError) as ctx:
            sumo_bridge.generate("monaco", 1, 1, via="7.42;43.73")
        self.assertIn("via '7.42'", str(ctx.exception))


class Chains(unittest.TestCase):
    """Edge choice and the fastest chain, on a toy graph."""

    def test_pick_edge_nearest_and_within_radius(self):
        dist = {"a": 5.0, "b": 2.0, "c": 2.0, "d": 40.0}
        self.assertEqual(sumo_places.pick_edge(dist, Place(0, 0), random.Random(1)), "b")
        picks = {sumo_places.pick_edge(dist, Place(0, 0, 10.0), random.Random(s)) for s in range(50)}
        self.assertEqual(picks, {"a", "b", "c"})
        self.assertEqual(sumo_places.pick_edge({"x": 90.0, "y": 80.0}, Place(0, 0, 10.0),
                                                random.Random(1)), "y")

    def test_cheapest_chain_picks_the_direction_that_avoids_a_detour(self):
        times = {("s", "v+"): 10.0, ("s", "v-"): 100.0, ("v+", "t"): 10.0, ("v-", "t"): 5.0}

        def find_route(a, b):
            t = times.get((a, b))
            return ([a, f"{a}>{b}", b], t) if t is not None else ([], math.inf)

        cost, route, last_leg, head_s = sumo_places.cheapest_chain(find_route,
                                                                   [["s"], ["v+", "v-"], ["t"]])
        self.assertEqual(route, ["s", "s>v+", "v+", "v+>t", "t"])
        self.assertAlmostEqual(cost, 20.0, delta=1e-12)
        self.assertEqual((last_leg, head_s), (2, 10.0))
        with self.assertRaises(ValueError) as ctx:
            sumo_places.cheapest_chain(find_route, [["s"], ["nowhere"]])
        self.assertIn("place 2", str(ctx.exception))

    def test_a_final_edge_used_before_is_replaced_by_the_nearest_unused_one(self):
        shapes = {"s": [(0.0, -90.0), (0.0, -10.0)], "t": [(0.0, 0.0), (10.0, 0.0)],
                  "u": [(0.0, 5.0), (10.0, 5.0)], "w": [(0.0, 50.0), (10.0, 50.0)]}
        index = sumo_places.PlaceIndex(shapes, {}, (-100.0, -100.0, 100.0, 100.0))
        router = sumo_places.PlaceRouter(None, index, sumo_places.PlacePlan(None, [], None),
                                         ["s", "t", "u", "w"], ["s", "t", "u", "w"],
                                         lambda a, b: ([a, b], 3.0))
        route, cost = router.unique_end(["s", "t", "s"], 10.0, "t", 1)
        self.assertEqual(route, ["s", "t", "s", "u"])
        self.assertAlmostEqual(cost, 13.0, delta=1e-12)


class MonacoRoutes(unittest.TestCase):
    """Missions through places on Monaco, with the real SUMO."""

    @classmethod
    def setUpClass(cls):
        cls.result = run(3, origin=FONTVIEILLE, via=f"{CASINO};{PORT}", destination=FONTVIEILLE)
        cls.via_edges = place_edges(CASINO, PORT)

    def test_missions_pass_the_places_in_order(self):
        self.assertEqual(len(self.result["missions"]), MISSIONS)
        for m in self.result["missions"]:
            route = m["route"].split()
            at = [min((route.index(e) for e in edges if e in route), default=-1)
                  for edges in self.via_edges]
            self.assertTrue(all(k > 0 for k in at), (m["vehicle_id"], at))
            self.assertLess(at[0], at[1], m["vehicle_id"])

    def test_round_trip_ends_on_an_edge_used_once(self):
        for m in self.result["missions"]:
            route = m["route"].split()
            self.assertNotIn(route[-1], route[:-1], m["vehicle_id"])
            self.assertLess(m["speed_mps"][-1], 0.1, m["vehicle_id"])

    def test_same_seed_gives_the_same_routes(self):
        again = run(3, origin=FONTVIEILLE, via=f"{CASINO};{PORT}", destination=FONTVIEILLE)
        self.assertEqual([m["route"] for m in again["missions"]],
                         [m["route"] for m in self.result["missions"]])

    def test_place_outside_the_network_is_named(self):
        with self.assertRaises(ValueError) as ctx:
            run(1, via="7.60,43.74")
        self.assertIn("via '7.6,43.74' is outside the network", str(ctx.exception))
        self.assertIn("longitude 7.40", str(ctx.exception))


if __name__ == "__main__":
    unittest.main()
