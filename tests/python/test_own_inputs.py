"""Tests of a user's own SUMO inputs: scripts/sumo_routes.py, sumo_own.py, sumo_driver.py.

The route files are checked against a given edge set, so no SUMO runs here
(tests/sumo_own.rs runs them). Run: .venv/bin/python -m unittest discover -s tests/python -v
"""

import sys
import tempfile
import unittest
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "scripts"))

import sumo_driver  # noqa: E402
import sumo_own  # noqa: E402
import sumo_routes  # noqa: E402

EDGES = {"a", "b", "c", "d"}
GOOD = """<routes>
    <vType id="myCar" accel="1.5"/>
    <route id="r" edges="a b"/>
    <flow id="f" from="a" to="d" begin="0" end="60" number="3"/>
    <vehicle id="v0" route="r" depart="0" type="myCar"/>
    <trip id="t" from="b" to="c" depart="5"/>
    <vehicle id="v1" depart="10"><route edges="c d"/><stop lane="d_0" duration="5"/></vehicle>
</routes>
"""


class Files(unittest.TestCase):
    """Route files written into a temporary folder."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = Path(self.tmp.name)

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, name: str, text: str) -> Path:
        path = self.dir / name
        path.write_text(text, encoding="utf-8")
        return path

    def demand(self, text: str, additional: str | None = None):
        adds = [self.write("a.add.xml", additional)] if additional else []
        return sumo_routes.read_demand([self.write("d.rou.xml", text)], adds, EDGES, "n.net.xml")

    def refused(self, text: str, *needles: str, additional: str | None = None) -> None:
        with self.assertRaises(ValueError) as ctx:
            self.demand(text, additional)
        for needle in needles:
            self.assertIn(needle, str(ctx.exception))


class Demand(Files):
    """What read_demand collects and refuses, with file and line."""

    def test_vehicles_trips_flows_routes_and_types_are_collected(self):
        d = self.demand(GOOD)
        self.assertEqual(sorted(d.entries), ["f", "t", "v0", "v1"])
        self.assertEqual(d.entries["v0"].vtype, "myCar")
        self.assertEqual(d.entries["t"].vtype, "DEFAULT_VEHTYPE")
        self.assertEqual(d.flows(), {"f"})
        self.assertEqual(d.entries["t"].at.line, 6)

    def test_unknown_edges_are_named_with_line_and_network(self):
        self.refused(GOOD.replace('edges="a b"', 'edges="a x y"'),
                     "d.rou.xml line 3", "<route id='r'> names edge 'x'", "n.net.xml",
                     "(and 1 more unknown edges)")
        self.refused(GOOD.replace('to="c"', 'to="z"'), "line 6", "<trip id='t'> names edge 'z'")
        self.refused(GOOD.replace('lane="d_0"', 'lane="q_0"'), "line 7", "names edge 'q'")

    def test_undefined_references_and_missing_routes_are_named(self):
        self.refused(GOOD.replace('route="r"', 'route="s"'), "line 5", "uses route 's'")
        self.refused(GOOD.replace('type="myCar"', 'type="bus"'), "line 5", "has type 'bus'")
        self.refused(GOOD.replace('<trip id="t" from="b" to="c"', '<vehicle id="t"'),
                     "line 6", "<vehicle id='t'> has no route")
        self.refused(GOOD.replace('id="v1"', 'id="v0"'), "line 7", "defined twice", "line 5")

    def test_departures_out_of_order_are_refused(self):
        self.refused(GOOD.replace('depart="10"', 'depart="2"'),
                     "line 7", "departs at 2 s, before <trip id='t'> (line 6, 5 s)", "sort the file")

    def test_malformed_and_foreign_files_are_refused(self):
        self.refused(GOOD[:120], "route file", "line 4, column 5", "not well-formed XML")
        self.refused("<net/>", "root element <net>, expected <routes> or <additional>")
        self.refused("<routes/>", "no vehicle, trip or flow")
        with self.assertRaises(ValueError) as ctx:
            sumo_routes.read_demand([self.dir / "none.rou.xml"], [], EDGES, "n")
        self.assertIn("route file", str(ctx.exception))
        self.assertIn("none.rou.xml not found", str(ctx.exception))

    def test_routes_and_types_of_additional_files_can_be_used(self):
        text = GOOD.replace('    <vType id="myCar" accel="1.5"/>\n', "")
        d = self.demand(text, additional='<additional><vType id="myCar"/></additional>')
        self.assertIn("myCar", d.vtypes)


class Selection(Files):
    """Which vehicles are recorded."""

    def test_ids_pick_vehicles_and_whole_flows(self):
        d = self.demand(GOOD)
        sel = sumo_routes.select(d, ["v0", "f"], None)
        self.assertTrue(sel.matches("v0", "myCar"))
        self.assertTrue(sel.matches("f.2", "DEFAULT_VEHTYPE"))
        self.assertFalse(sel.matches("t", "DEFAULT_VEHTYPE"))
        self.assertFalse(sel.matches("v1", "DEFAULT_VEHTYPE"))

    def test_a_vtype_id_picks_its_vehicles(self):
        sel = sumo_routes.select(self.demand(GOOD), None, "myCar")
        self.assertTrue(sel.matches("v0", "myCar"))
        self.assertFalse(sel.matches("t", "DEFAULT_VEHTYPE"))

    def test_unknown_ids_types_and_empty_selections_are_refused(self):
        d = self.demand(GOOD)
        for ids, vtype, needle in ((["v0", "nope"], None, "vehicle id(s) nope not in"),
                                   (None, "bus", "vType 'bus' is not defined"),
                                   (["t"], "myCar", "no vehicle of the route files has vType")):
            with self.assertRaises(ValueError) as ctx:
                sumo_routes.select(d, ids, vtype)
            self.assertIn(needle, str(ctx.exception))


class Config(Files):
    """scripts/sumo_routes.read_sumocfg."""

    def test_paths_are_resolved_against_the_configuration(self):
        self.write("d.rou.xml", GOOD)
        self.write("n.net.xml", "<net/>")
        cfg = sumo_routes.read_sumocfg(self.write("c.sumocfg", (
            '<configuration><input><net-file value="n.net.xml"/>'
            '<route-files value="d.rou.xml"/></input>'
            '<time><begin value="100"/><end value="900"/></time></configuration>')))
        self.assertEqual(cfg.net_file, self.dir / "n.net.xml")
        self.assertEqual(cfg.route_files, [self.dir / "d.rou.xml"])
        self.assertEqual((cfg.begin_s, cfg.end_s), (100.0, 900.0))

    def test_missing_net_file_or_named_files_are_refused(self):
        for text, needle in (
                ("<configuration><input/></configuration>", "has no <net-file"),
                ('<configuration><input><net-file value="x.net.xml"/></input></configuration>',
                 "line 1: <net-file> names"),
                ('<configuration><time><end value="soon"/></time></configuration>',
                 "<end value='soon'> is not a number"),
                ("<routes/>", "root element <routes>")):
            with self.assertRaises(ValueError) as ctx:
                sumo_routes.read_sumocfg(self.write("c.sumocfg", text))
            self.assertIn(needle, str(ctx.exception))


class OwnRun(Files):
    """scripts/sumo_own.py without SUMO: time window, retyped copies, mission ids."""

    def test_the_run_stops_at_the_duration_or_the_configuration_end(self):
        sel = sumo_routes.Selection(None, None, frozenset())
        own = sumo_own.OwnDemand("n", Path("n.net.xml"), None, [], [], 100.0, 900.0, sel, "")
        self.assertEqual(own.limit_s(60.0), 160.0)
        self.assertEqual(own.limit_s(0.0), 900.0)
        own.end_s = None
        self.assertEqual(own.limit_s(0.0), 100.0 + sumo_own.OWN_MAX_DURATION_S)

    def test_selected_vehicles_get_the_users_type(self):
        path = self.write("d.rou.xml", GOOD)
        sel = sumo_routes.Selection(frozenset({"v1", "f"}), None, frozenset({"f"}))
        own = sumo_own.OwnDemand("n", Path("n"), None, [path], [], 0.0, None, sel, "")
        (copy,) = sumo_own.retyped_routes(own, "h2car", self.dir)
        text = copy.read_text(encoding="utf-8")
        self.assertIn('<flow id="f" from="a" to="d" begin="0" end="60" number="3" type="h2car"',
                      text)
        self.assertIn('<vehicle id="v1" depart="10" type="h2car"', text)
        self.assertIn('<vehicle id="v0" route="r" depart="0" type="myCar"', text)

    def test_vehicle_ids_that_give_the_same_mission_id_are_refused(self):
        sumo_own.check_unique_ids(["a.b", "a_b", "c"])
        with self.assertRaises(ValueError) as ctx:
            sumo_own.check_unique_ids(["a b", "a_b"])
        self.assertIn("same mission id", str(ctx.exception))


class UserVType(Files):
    """scripts/sumo_driver.py: the user's vType file."""

    def test_driver_values_override_the_files_attributes(self):
        path = self.write("t.add.xml", '<additional><vType id="h2" accel="1.2" sigma="0.5">'
                                       '<param key="k" value="v"/></vType></additional>')
        vt = sumo_driver.read_vtype_file(path)
        xml = vt.xml(sumo_driver.driver_of("eidm", accel=1.0))
        self.assertIn('accel="1.0"', xml)
        self.assertIn('carFollowModel="EIDM"', xml)
        self.assertIn('<param key="k" value="v"', xml)
        self.assertEqual(vt.describe(), "h2 (t.add.xml)")
        add = sumo_driver.additional_xml(sumo_driver.driver_of(tau=1.5), vt)
        self.assertEqual(add.count("<vType"), 2)
        self.assertIsNone(sumo_driver.additional_xml(sumo_driver.driver_of(), None))

    def test_files_without_exactly_one_vtype_are_refused(self):
        for text, needle in (("<additional/>", "has 0 <vType> elements"),
                             ('<additional><vType id="a"/><vType id="b"/></additional>',
                              "has 2 <vType> elements ('a', 'b')"),
                             ('<vType id="DEFAULT_VEHTYPE"/>', "SUMO's default type"),
                             ("<vType", "not well-formed")):
            with self.assertRaises(ValueError) as ctx:
                sumo_driver.read_vtype_file(self.write("t.xml", text))
            self.assertIn(needle, str(ctx.exception))

    def test_vtype_argument_is_a_file_or_an_id(self):
        self.assertEqual(sumo_driver.vtype_arg("car.add.xml"), ("car.add.xml", None))
        self.assertEqual(sumo_driver.vtype_arg("myCar"), (None, "myCar"))
        self.assertEqual(sumo_driver.vtype_arg(None), (None, None))


if __name__ == "__main__":
    unittest.main()
