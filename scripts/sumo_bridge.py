#!/usr/bin/env python3
"""Generate 1 Hz driving missions from a SUMO network with elevation (libsumo).

Module use (this is what the Rust side calls through pyo3):

    import sumo_bridge
    out = sumo_bridge.generate("monaco", seed=1, missions=50, demand=1.0)
    out = sumo_bridge.generate("andorra", seed=1, missions=3, demand=0.05,
                               origin="1.5212,42.5069", via="1.7194,42.5402",
                               destination="1.7318,42.5445")

CLI:

    .venv/bin/python scripts/sumo_bridge.py --network monaco --missions 50 --seed 1 --out DIR
        [--from LON,LAT[,RADIUS_M]] [--via 'LON,LAT[,R];LON,LAT[,R]...'] [--to LON,LAT[,R]]
        [--car-following krauss|eidm] [--sigma S] [--tau S] [--accel A] [--decel D]

writes DIR/<mission_id>.csv (one cycle per mission) and DIR/index.csv.
See sumo-networks/README.md for the demand model, the formats and the rules
by which trips are dropped.
"""

from __future__ import annotations

import argparse
import math
import os
import random
import re
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from sumo_driver import (  # noqa: E402
    CAR_FOLLOWING_MODELS, VTYPE_ID, Driver, UserVType, additional_xml, driver_of, read_vtype_file,
    vtype_arg)
from sumo_own import (  # noqa: E402
    OwnDemand, check_missions, check_unique_ids, own_demand, own_sumo_extra, record_own,
    simulated_s)
from sumo_output import (  # noqa: E402,F401  (re-exported: the bridge's file helpers)
    CSV_HEADER, INDEX_HEADER, SUMO_VERSION, count_stops, cycle_text, elevation_gain, index_row,
    mission_id, write_cycle, write_outputs)
from sumo_places import PlacePlan, PlaceRouter, place_index, place_plan  # noqa: E402
from sumo_trace import MAX_ACCEL_MPS2, Trace, mission_record, peak_acceleration  # noqa: E402,F401

# Missions: target travel time drawn uniformly from this range (s) ...
MISSION_TARGET_S = (600.0, 2400.0)
# ... estimated as free-flow time / this factor (signals, turns, traffic; measured).
FREE_FLOW_SPEED_SHARE = 0.7
# One mission vehicle is released every MISSION_HEADWAY_S seconds.
MISSION_HEADWAY_S = 10.0
# Extra mission vehicles simulated so that drops still leave `missions` complete.
MISSION_SPARE_FRACTION = 0.15
# Background traffic at demand = 1: vehicles inserted per hour per km of car lane.
BACKGROUND_VEH_PER_H_PER_LANE_KM = 20.0
# Background trips: accepted free-flow travel time range (s).
BACKGROUND_TRIP_S = (90.0, 600.0)
# Highest accepted demand multiplier: Monaco is gridlocked well below it (see README).
MAX_DEMAND = 5.0
# Automatic duration: last mission release + this many seconds, capped at MAX_DURATION_S.
AUTO_TAIL_S = 3.0 * MISSION_TARGET_S[1]
# Missions through given places: the tail is at least this many times the longest
# mission's free-flow travel time.
AUTO_TAIL_FREE_FLOW_FACTOR = 3.0
MAX_DURATION_S = 6.0 * 3600.0
# Edges shorter than this are not used as origin or destination (m).
MIN_END_EDGE_M = 30.0
# Networks whose heights are not the real terrain, and what they are instead: the
# note is written into every cycle file of such a network (`# terrain: ...`).
TERRAIN_NOTES = {
    "berlin": "flat reference (every height 0 m), not Berlin's real relief",
}


# --------------------------------------------------------------------------- inputs

def default_repo_root() -> Path:
    """The repository root: the parent of this script's folder."""
    return Path(__file__).resolve().parent.parent


def available_networks(repo_root: Path) -> list[str]:
    """Names of the networks built in <repo_root>/sumo-networks/."""
    base = repo_root / "sumo-networks"
    if not base.is_dir():
        return []
    return sorted(p.name for p in base.iterdir() if (p / f"{p.name}.net.xml.gz").is_file())


def resolve_network(network: str, repo_root: Path) -> tuple[str, Path]:
    """Return (name, net file) for a network name or a path to a .net.xml(.gz)."""
    looks_like_path = network.endswith((".net.xml", ".net.xml.gz")) or os.sep in network
    if looks_like_path:
        path = Path(network)
        name = re.sub(r"\.net\.xml(\.gz)?$", "", path.name)
    else:
        name, path = network, repo_root / "sumo-networks" / network / f"{network}.net.xml.gz"
    if not path.is_file():
        raise ValueError(f"network file {path} not found (network {network!r}); available "
                         f"networks in {repo_root / 'sumo-networks'}: {available_networks(repo_root)}")
    return name, path


def validate_request(seed: int, missions: int, demand: float, duration_s: float) -> None:
    """Raise ValueError for a request that cannot be simulated."""
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**31:
        raise ValueError(f"seed must be an integer in [0, 2^31), got {seed!r}")
    if isinstance(missions, bool) or not isinstance(missions, int) or missions <= 0:
        raise ValueError(f"missions must be a positive integer, got {missions!r}")
    if not isinstance(demand, (int, float)) or not math.isfinite(demand) or demand <= 0:
        raise ValueError(f"demand must be a finite number > 0, got {demand!r}")
    if demand > MAX_DEMAND:
        raise ValueError(f"demand {demand} is above {MAX_DEMAND}: the network cannot insert "
                         f"that much background traffic (gridlock); use 0 < demand <= {MAX_DEMAND}")
    if not isinstance(duration_s, (int, float)) or not math.isfinite(duration_s) \
            or duration_s < 0 or duration_s > MAX_DURATION_S:
        raise ValueError(f"duration_s must be 0 (automatic) or in (0, {MAX_DURATION_S:.0f}] s, "
                         f"got {duration_s!r}")


# --------------------------------------------------------------------------- network queries

@dataclass
class RoadNet:
    """Car-usable edges of the running simulation."""
    end_edges: list[str]          # origins/destinations: car edges >= MIN_END_EDGE_M, mutually reachable
    lengths: dict[str, float]     # edge id -> length (m) of its first car lane
    lane_km: float                # total length of car lanes (km)
    car_lane: dict[str, int]      # edge id -> index of its rightmost car lane
    core_edges: list[str]         # car edges of the largest strongly connected part (sorted)


def lane_allows_car(sumo, lane_id: str) -> bool:
    """True when a lane admits vclass passenger."""
    allowed = sumo.lane.getAllowed(lane_id)
    if allowed:
        return "passenger" in allowed
    return "passenger" not in sumo.lane.getDisallowed(lane_id)


def car_graph(sumo):
    """Car edges: edge -> (length, index) of its first car lane, edge -> successors, lane km."""
    lengths, succ, lane_m = {}, {}, 0.0
    for edge in sorted(sumo.edge.getIDList()):
        if edge.startswith(":"):
            continue
        for k in range(sumo.edge.getLaneNumber(edge)):
            lane = f"{edge}_{k}"
            if not lane_allows_car(sumo, lane):
                continue
            length = sumo.lane.getLength(lane)
            lane_m += length
            lengths.setdefault(edge, (length, k))
            for link in sumo.lane.getLinks(lane):
                if lane_allows_car(sumo, link[0]):
                    succ.setdefault(edge, set()).add(link[0].rsplit("_", 1)[0])
    return lengths, {e: sorted(s) for e, s in succ.items()}, lane_m / 1000.0


def reachable(start: str, succ: dict[str, list[str]]) -> set:
    """Edges reachable from `start` along `succ`."""
    seen, todo = {start}, [start]
    while todo:
        for nxt in succ.get(todo.pop(), ()):
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    return seen


def largest_strong_component(edges: list[str], succ: dict[str, list[str]]) -> set:
    """The largest set of edges that can all reach each other (forward-backward search)."""
    pred: dict[str, list[str]] = {}
    for e, nxts in succ.items():
        for n in nxts:
            pred.setdefault(n, []).append(e)
    best, left = set(), set(edges)
    for e in edges:  # sorted order, so the result is deterministic
        if e not in left:
            continue
        comp = reachable(e, succ) & reachable(e, pred)
        left -= comp
        if len(comp) > len(best):
            best = comp
        if len(best) >= len(left):
            break
    return best


def road_net(sumo) -> RoadNet:
    """Collect the car edges of the loaded network; ends lie in its largest strong component."""
    first_lane, succ, lane_km = car_graph(sumo)
    core = largest_strong_component(list(first_lane), succ)
    ends = [e for e, (length, _) in first_lane.items() if length >= MIN_END_EDGE_M and e in core]
    return RoadNet(ends, {e: v[0] for e, v in first_lane.items()}, lane_km,
                   {e: v[1] for e, v in first_lane.items()}, sorted(core))


def reverse_of(edge: str) -> str:
    """Id of the opposite-direction edge in OSM-derived nets ('-123#0' <-> '123#0')."""
    return edge[1:] if edge.startswith("-") else f"-{edge}"


def find_route(sumo, src: str, dst: str) -> tuple[list[str], float]:
    """Shortest route src -> dst for a passenger car; ([], inf) when none exists."""
    stage = sumo.simulation.findRoute(src, dst, vType="DEFAULT_VEHTYPE")
    edges = list(stage.edges)
    if not edges or not math.isfinite(stage.travelTime) or stage.travelTime < 0:
        return [], math.inf
    return edges, float(stage.travelTime)


# --------------------------------------------------------------------------- demand

@dataclass
class Trip:
    """One vehicle to insert: id, route, release time and end positions."""
    vehicle_id: str
    edges: list[str]
    depart_s: float
    depart_pos: float
    arrival_pos: float


def mission_route(sumo, net: RoadNet, rng: random.Random, target_s: float) -> list[str]:
    """Chain shortest routes through random via edges until the estimated time reaches target_s.

    The estimate is the free-flow travel time / FREE_FLOW_SPEED_SHARE.

    A leg whose first step is a U-turn onto the reverse of the current edge is
    rejected (up to 20 tries per leg; then the U-turn is accepted). Legs are
    added until the last edge occurs only once, so the final stop is unambiguous.
    """
    route = [rng.choice(net.end_edges)]
    total = 0.0
    while total < target_s * FREE_FLOW_SPEED_SHARE or route[-1] in route[:-1]:  # the final stop edge must be unique
        leg, leg_s = [], math.inf
        for attempt in range(20):
            via = rng.choice(net.end_edges)
            if via == route[-1]:
                continue
            leg, leg_s = find_route(sumo, route[-1], via)
            uturn = len(leg) > 1 and leg[1] == reverse_of(route[-1])
            if leg and (not uturn or attempt == 19):
                break
            leg = []
        if not leg:
            break
        route.extend(leg[1:])
        total += leg_s
    return route


def mission_trip(i: int, edges: list[str], net: RoadNet, rng: random.Random) -> Trip:
    """Mission i on `edges`: released at i * MISSION_HEADWAY_S, random end positions."""
    first, last = net.lengths[edges[0]], net.lengths[edges[-1]]
    return Trip(f"m{i:05d}", edges, i * MISSION_HEADWAY_S,
                rng.uniform(0.1, 0.4) * first, rng.uniform(0.5, 0.9) * last)


def mission_trips(sumo, net: RoadNet, rng: random.Random, count: int) -> list[Trip]:
    """The long mission trips (random chains), released every MISSION_HEADWAY_S seconds."""
    trips = []
    for i in range(count):
        target = rng.uniform(*MISSION_TARGET_S)
        trips.append(mission_trip(i, mission_route(sumo, net, rng, target), net, rng))
    return trips


def place_trips(sumo, net: RoadNet, rng: random.Random, count: int,
                plan: PlacePlan) -> tuple[list[Trip], float]:
    """Mission trips through the plan's places; also the longest free-flow time (s)."""
    index = place_index(sumo, {e: net.car_lane[e] for e in net.core_edges})
    router = PlaceRouter(sumo, index, plan, net.end_edges, net.core_edges,
                         lambda a, b: find_route(sumo, a, b))
    trips, longest = [], 0.0
    for i in range(count):
        edges, free_flow_s = router.route(rng)
        trips.append(mission_trip(i, edges, net, rng))
        longest = max(longest, free_flow_s)
    return trips, longest


def background_trips(sumo, net: RoadNet, rng: random.Random, demand: float,
                     until_s: float) -> list[Trip]:
    """Short random trips: a Poisson stream of demand * rate * lane-km vehicles per hour."""
    rate_per_s = demand * BACKGROUND_VEH_PER_H_PER_LANE_KM * net.lane_km / 3600.0
    trips, t = [], rng.expovariate(rate_per_s)
    while t < until_s:
        for _ in range(10):
            src, dst = rng.choice(net.end_edges), rng.choice(net.end_edges)
            edges, tt = find_route(sumo, src, dst) if src != dst else ([], math.inf)
            if edges and BACKGROUND_TRIP_S[0] <= tt <= BACKGROUND_TRIP_S[1]:
                trips.append(Trip(f"b{len(trips):06d}", edges, math.floor(t),
                                  rng.uniform(0.0, 0.5) * net.lengths[src],
                                  rng.uniform(0.5, 1.0) * net.lengths[dst]))
                break
        t += rng.expovariate(rate_per_s)
    return trips


def insert(sumo, trip: Trip, stop_lane: int | None = None, type_id: str = VTYPE_ID) -> None:
    """Add a trip of vType `type_id`: standing start; braking to 0 at the arrival position.

    With `stop_lane` the vehicle also makes a 1 s stop on that lane at its
    arrival position, so it surely stands before it leaves the network.
    """
    route_id = f"r_{trip.vehicle_id}"
    sumo.route.add(route_id, trip.edges)
    sumo.vehicle.add(trip.vehicle_id, route_id, typeID=type_id,
                     depart=f"{trip.depart_s:.0f}", departLane="best",
                     departPos=f"{trip.depart_pos:.2f}", departSpeed="0",
                     arrivalPos=f"{trip.arrival_pos:.2f}", arrivalSpeed="0")
    if stop_lane is not None:
        sumo.vehicle.setStop(trip.vehicle_id, trip.edges[-1], pos=trip.arrival_pos,
                             laneIndex=stop_lane, duration=1.0)


# --------------------------------------------------------------------------- recording

@dataclass
class RunState:
    """Mission bookkeeping during the simulation."""
    trips: dict[str, Trip]
    traces: dict[str, Trace] = field(default_factory=dict)
    finished: set = field(default_factory=set)
    teleported: set = field(default_factory=set)

    def pending(self) -> bool:
        """True while some mission vehicle has neither arrived nor teleported."""
        return len(self.finished) + len(self.teleported) < len(self.trips)


def step(sumo, state: RunState) -> None:
    """Advance one second and record the mission vehicles."""
    sumo.simulationStep()
    now = sumo.simulation.getTime()
    for vid in sumo.simulation.getStartingTeleportIDList():
        if vid in state.trips:
            state.teleported.add(vid)
    for vid in sumo.simulation.getArrivedIDList():
        if vid in state.traces and vid not in state.teleported:
            state.traces[vid].close_at_standstill(state.trips[vid].arrival_pos)
            state.finished.add(vid)
    for vid in sumo.simulation.getDepartedIDList():
        if vid in state.trips:
            state.traces[vid] = Trace(depart_s=now)
    for vid, trace in state.traces.items():
        if vid not in state.finished and vid not in state.teleported:
            trace.sample(sumo, vid, now)


def sumo_args(net_file: Path, seed: int, log_path: str, extra=()) -> list[str]:
    """Command line for the in-process SUMO; `extra` (vType, route files) follows `-n NET`."""
    return ["sumo", "-n", str(net_file), *extra, "--step-length", "1", "--seed", str(seed),
            "--no-step-log", "--duration-log.disable", "--no-warnings",
            "--log", log_path, "--collision.action", "warn", "--threads", "1"]


def extra_metadata(name: str, driver: Driver, user_vtype: UserVType | None = None,
                   demand: str | None = None) -> list[tuple[str, str]]:
    """The `# key: value` lines a network's cycle files carry after `# route`.

    terrain (a network without real heights), driver (options given), vtype
    (the missions' type from a file), demand (a user's route files or
    configuration, by file name).
    """
    out = []
    if name in TERRAIN_NOTES:
        out.append(("terrain", TERRAIN_NOTES[name]))
    if not driver.is_default():
        out.append(("driver", driver.describe()))
    if user_vtype is not None:
        out.append(("vtype", user_vtype.describe()))
    if demand is not None:
        out.append(("demand", demand))
    return out


def start_sumo(sumo, net_file: Path, seed: int, log_path: str, additional: str | None) -> None:
    """Start SUMO; vehicle types other than the default go in through a temporary file."""
    if additional is None:
        sumo.start(sumo_args(net_file, seed, log_path))
        return
    fd, vtype_file = tempfile.mkstemp(prefix="sumo_bridge-vtype-", suffix=".add.xml")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(additional)
        sumo.start(sumo_args(net_file, seed, log_path, ["--additional-files", vtype_file]))
    finally:
        os.unlink(vtype_file)


def import_libsumo():
    """Import libsumo, setting PROJ_LIB/PROJ_DATA from the installed SUMO if unset."""
    try:
        import sumo as sumo_pkg
        proj = os.path.join(sumo_pkg.SUMO_HOME, "data", "proj")
        os.environ.setdefault("SUMO_HOME", sumo_pkg.SUMO_HOME)
        os.environ.setdefault("PROJ_LIB", proj)
        os.environ.setdefault("PROJ_DATA", proj)
        import libsumo
    except ImportError as exc:
        raise RuntimeError("libsumo is not installed: run `bash scripts/setup.sh` and use "
                           ".venv/bin/python (or its site-packages)") from exc
    return libsumo


def generate(network: str, seed: int, missions: int, demand: float = 1.0,
             duration_s: float = 0.0, log_path: str | None = None,
             repo_root: str | None = None, origin=None, via=None,
             destination=None, car_following=None, sigma=None, tau=None,
             accel=None, decel=None, routes=None, sumocfg=None, vehicle_ids=None,
             vtype_file=None, vtype_id=None) -> dict:
    """Simulate `network` and return up to `missions` completed long trips at 1 Hz.

    `origin`, `via` and `destination` (optional) make every mission start,
    pass and end at given places: `LON,LAT[,RADIUS_M]` strings (via:
    `;`-separated) or (lon, lat[, radius_m]) tuples (via: a list of them).
    See the module doc and sumo-networks/README.md for the demand model and the
    returned structure. `car_following` ("krauss" or "eidm") and the vType
    parameters `sigma`, `tau`, `accel`, `decel` set the driver of every
    vehicle; all None (default) keeps SUMO's default vehicle type. Raises
    ValueError for unknown networks, impossible requests, driver values out of
    range and places that are malformed or outside the network.

    `vtype_file`: a file with one vType, the type of the mission vehicles (the
    driver values override its attributes). `routes` (route files) or
    `sumocfg` (a SUMO configuration, which names the network; `network` None)
    replace the built-in demand, see scripts/sumo_own.py and `generate_own`.
    """
    root = Path(repo_root) if repo_root else default_repo_root()
    driver = driver_of(car_following, sigma, tau, accel, decel)
    user_vtype = read_vtype_file(vtype_file) if vtype_file is not None else None
    if routes or sumocfg:
        plan = place_plan(origin, via, destination)
        if plan.given() or demand != 1.0:
            raise ValueError("places and demand shape the built-in demand; with routes or "
                             "sumocfg the route files are the whole demand: leave them out")
        if vtype_id is not None and (user_vtype is not None or not driver.is_default()):
            raise ValueError(f"vtype_id {vtype_id!r} picks the missions by their own type: "
                             f"give its attributes in the route files, not a vtype_file or "
                             f"driver values")
        own = own_demand(network, lambda n: resolve_network(n, root), routes, sumocfg,
                         vehicle_ids, vtype_id)
        return generate_own(own, seed, missions, duration_s, log_path, driver, user_vtype)
    if vehicle_ids or vtype_id:
        raise ValueError("vehicle_ids and vtype_id select vehicles of route files: give routes "
                         "or sumocfg (for the built-in demand, give the type as vtype_file)")
    check_builtin_vtype(user_vtype)
    name, net_file = resolve_network(network, root)
    validate_request(seed, missions, demand, duration_s)
    plan = place_plan(origin, via, destination)
    sumo = import_libsumo()
    if log_path is None:
        log_path = os.path.join(tempfile.gettempdir(), f"sumo_bridge-{os.getpid()}.log")
    rng = random.Random(seed)
    start_sumo(sumo, net_file, seed, log_path, additional_xml(driver, user_vtype))
    mission_type = user_vtype.vtype_id if user_vtype else VTYPE_ID
    try:
        net = road_net(sumo)
        if not net.end_edges:
            raise ValueError(f"network file {net_file} has no edge usable by passenger cars")
        count = missions + math.ceil(MISSION_SPARE_FRACTION * missions) + 1
        tail = AUTO_TAIL_S
        if plan.given():
            trips, longest_s = place_trips(sumo, net, rng, count, plan)
            tail = max(tail, AUTO_TAIL_FREE_FLOW_FACTOR * longest_s)
        else:
            trips = mission_trips(sumo, net, rng, count)
        last_release = trips[-1].depart_s
        limit = duration_s if duration_s > 0 else min(MAX_DURATION_S, last_release + tail)
        background = background_trips(sumo, net, rng, demand, limit)
        for trip in sorted(trips + background, key=lambda t: (t.depart_s, t.vehicle_id)):
            is_mission = trip.vehicle_id.startswith("m")
            insert(sumo, trip, net.car_lane[trip.edges[-1]] if is_mission else None,
                   mission_type if is_mission else VTYPE_ID)
        state = RunState({t.vehicle_id: t for t in trips})
        while state.pending() and sumo.simulation.getTime() < limit:
            step(sumo, state)
        simulated = float(sumo.simulation.getTime())
    finally:
        sumo.close()
    harsh = {v for v in state.finished if peak_acceleration(state.traces[v]) > MAX_ACCEL_MPS2}
    done = sorted(state.finished - harsh)
    return {"network": name, "seed": seed, "dropped_teleported": len(state.teleported),
            "dropped_unfinished": len(trips) - len(state.finished) - len(state.teleported),
            "dropped_hard_braking": len(harsh),
            "simulated_s": simulated, "metadata": extra_metadata(name, driver, user_vtype),
            "missions": [mission_record(v, state.trips[v].edges, state.traces[v])
                         for v in done[:missions]]}


def check_builtin_vtype(user_vtype: UserVType | None) -> None:
    """The built-in demand routes passenger cars: a user vType must be one (or say no vClass)."""
    vclass = user_vtype.element.get("vClass") if user_vtype else None
    if vclass not in (None, "passenger"):
        raise ValueError(f"vType file {user_vtype.source}: vClass {vclass!r}; the built-in demand "
                         f"routes passenger cars: use vClass=\"passenger\" or bring route files")


def generate_own(own: OwnDemand, seed: int, missions: int, duration_s: float,
                 log_path: str | None, driver: Driver, user_vtype: UserVType | None) -> dict:
    """Run a user's demand; return the selected vehicles that arrived (all when missions is 0).

    Dropped: vehicles SUMO teleported, those still driving at the end of the
    run, and those braking harder than MAX_ACCEL_MPS2. With a configuration,
    SUMO starts from it; its begin and end times hold unless `duration_s` > 0.
    """
    validate_request(seed, 1, 1.0, duration_s)  # the seed and the duration
    check_missions(missions)
    sumo = import_libsumo()
    if log_path is None:
        log_path = os.path.join(tempfile.gettempdir(), f"sumo_bridge-{os.getpid()}.log")
    with tempfile.TemporaryDirectory(prefix="sumo_bridge-own-") as work:
        extra = own_sumo_extra(own, Path(work), additional_xml(driver, user_vtype),
                               user_vtype.vtype_id if user_vtype else None)
        sumo.start(sumo_args(own.net_file, seed, log_path, extra))
        try:
            state = record_own(sumo, own.selection, own.limit_s(duration_s))
            simulated = simulated_s(sumo, own)
        finally:
            sumo.close()
    harsh = {v for v in state.finished if peak_acceleration(state.traces[v]) > MAX_ACCEL_MPS2}
    done = sorted(state.finished - harsh)[:missions or None]
    check_unique_ids(done)
    return {"network": own.name, "seed": seed, "dropped_teleported": len(state.teleported),
            "dropped_unfinished": len(state.traces) - len(state.finished) - len(state.teleported),
            "dropped_hard_braking": len(harsh), "simulated_s": simulated,
            "metadata": extra_metadata(own.name, driver, user_vtype, own.source),
            "missions": [mission_record(v, state.routes[v], state.traces[v]) for v in done]}


def main(argv: list[str] | None = None) -> int:
    """CLI: generate missions and write them as cycle CSV files."""
    ap = argparse.ArgumentParser(description="Generate driving missions with SUMO (libsumo).")
    ap.add_argument("--network", help="network name (sumo-networks/<name>) or .net.xml(.gz) path")
    ap.add_argument("--missions", type=int, default=None,
                    help="completed missions wanted (with --routes/--sumocfg: at most; default all)")
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--demand", type=float, default=1.0, help="background traffic multiplier")
    ap.add_argument("--duration", type=float, default=0.0, help="simulated time limit in s (0 = automatic)")
    ap.add_argument("--out", required=True, type=Path, help="output folder")
    ap.add_argument("--log", default=None, help="SUMO log file (default: a temp file)")
    ap.add_argument("--from", dest="origin", metavar="LON,LAT[,RADIUS_M]", default=None,
                    help="missions start on the car edge nearest to this place (with a radius: "
                         "a random one within it); default a random edge")
    ap.add_argument("--via", metavar="LON,LAT[,R][;LON,LAT[,R]...]", default=None,
                    help="missions pass the edges nearest to these places, in order")
    ap.add_argument("--to", dest="destination", metavar="LON,LAT[,RADIUS_M]", default=None,
                    help="missions end on the car edge nearest to this place")
    ap.add_argument("--car-following", choices=sorted(CAR_FOLLOWING_MODELS), default=None,
                    help="car-following model of every vehicle (default: SUMO's default type, Krauss)")
    for name, help_text in (("sigma", "driver imperfection (Krauss), [0, 1]"),
                            ("tau", "desired time headway, s"), ("accel", "maximum acceleration, m/s2"),
                            ("decel", "comfortable deceleration, m/s2")):
        ap.add_argument(f"--{name}", type=float, default=None, help=help_text)
    ap.add_argument("--routes", action="append", type=Path, help="route file (repeatable)")
    ap.add_argument("--sumocfg", type=Path, help="SUMO configuration (network and routes)")
    ap.add_argument("--vehicle-ids", help="comma-separated vehicle or flow ids to record")
    ap.add_argument("--vtype", help="file with one vType (the missions' type), or a vType id "
                                    "of the route files (record its vehicles)")
    args = ap.parse_args(argv)
    own = bool(args.routes or args.sumocfg)
    if args.missions is None and not own:
        ap.error("--missions is required (unless --routes or --sumocfg)")
    vtype_file, vtype_id = vtype_arg(args.vtype)
    try:
        result = generate(args.network, args.seed, args.missions or 0, args.demand, args.duration,
                          log_path=args.log, origin=args.origin, via=args.via,
                          destination=args.destination, car_following=args.car_following,
                          sigma=args.sigma, tau=args.tau, accel=args.accel, decel=args.decel,
                          routes=args.routes, sumocfg=args.sumocfg,
                          vehicle_ids=args.vehicle_ids.split(",") if args.vehicle_ids else None,
                          vtype_file=vtype_file, vtype_id=vtype_id)
    except ValueError as exc:
        print(f"sumo_bridge: error: {exc}", file=sys.stderr)
        return 2
    write_outputs(args.out, result)
    print(f"{len(result['missions'])} missions written to {args.out} "
          f"(dropped: {result['dropped_teleported']} teleported, "
          f"{result['dropped_unfinished']} unfinished; simulated {result['simulated_s']:.0f} s)",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
