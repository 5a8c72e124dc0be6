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
from sumo_places import PlacePlan, place_plan  # noqa: E402
from sumo_demand import (  # noqa: E402,F401  (re-exported: the demand model)
    AUTO_TAIL_S, BACKGROUND_TRIP_S, BACKGROUND_VEH_PER_H_PER_LANE_KM, FIRST_BLOCK_MISSIONS,
    MISSION_HEADWAY_S, MISSION_TARGET_S, WARM_UP_S, RoadNet, Trip, background_trips,
    block_missions, block_trips, find_route, road_net, stream)
from sumo_trace import MAX_ACCEL_MPS2, Trace, mission_record, peak_acceleration  # noqa: E402,F401

# Progress is reported every this many simulated seconds (when a callback is given).
PROGRESS_EVERY_S = 60
# Highest accepted demand multiplier: Monaco is gridlocked well below it (see README).
MAX_DEMAND = 5.0
# Longest simulated time of one run (s).
MAX_DURATION_S = 6.0 * 3600.0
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
    if 0 < duration_s <= WARM_UP_S:
        raise ValueError(f"duration_s {duration_s:g} s leaves no time for missions: each run "
                         f"starts with {WARM_UP_S:.0f} s of background traffic alone; use 0 "
                         f"(automatic) or more than {WARM_UP_S:.0f} s")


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
    """Mission bookkeeping during the simulation.

    `needed`: how many kept missions (arrived, not teleported, not braking
    harder than MAX_ACCEL_MPS2) the request still wants from this run, in
    vehicle-id order. The run may stop once the missions with the lowest
    ids are all settled and hold that many kept ones (`have_needed`).
    """
    trips: dict[str, Trip]
    needed: int = 0
    traces: dict[str, Trace] = field(default_factory=dict)
    finished: set = field(default_factory=set)
    teleported: set = field(default_factory=set)
    harsh: set = field(default_factory=set)
    order: list = field(init=False)
    settled_prefix: int = 0
    kept_in_prefix: int = 0

    def __post_init__(self):
        self.order = sorted(self.trips)

    def pending(self) -> bool:
        """True while some mission vehicle has neither arrived nor teleported."""
        return len(self.finished) + len(self.teleported) < len(self.trips)

    def have_needed(self) -> bool:
        """True once the settled missions with the lowest ids hold `needed` kept ones.

        Nothing a later step simulates changes a settled mission, so these are
        the missions a run to the end would return first.
        """
        while self.settled_prefix < len(self.order):
            vid = self.order[self.settled_prefix]
            if vid in self.teleported:
                pass
            elif vid in self.finished:
                self.kept_in_prefix += vid not in self.harsh
            else:
                break
            self.settled_prefix += 1
        return 0 < self.needed <= self.kept_in_prefix

    def prefix(self) -> set:
        """The ids of the settled missions counted by `have_needed`."""
        return set(self.order[:self.settled_prefix])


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
            if peak_acceleration(state.traces[vid]) > MAX_ACCEL_MPS2:
                state.harsh.add(vid)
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


@dataclass
class Setup:
    """What every block of one request shares."""
    sumo: object
    net_file: Path
    seed: int
    demand: float
    duration_s: float
    driver: Driver
    user_vtype: UserVType | None
    plan: PlacePlan
    progress: object = None     # callable(kept, wanted, simulated_s), or None
    wanted: int = 0


@dataclass
class BlockResult:
    """The completed missions of one block (sorted by vehicle id) and its counts."""
    missions: list = field(default_factory=list)
    teleported: int = 0
    unfinished: int = 0
    hard_braking: int = 0
    simulated_s: float = 0.0


def run_block(setup: Setup, block: int, log_path: str, before: BlockResult) -> BlockResult:
    """Simulate one block in a SUMO run of its own (seeded from (seed, block)).

    `before` holds what earlier blocks gave; it is only used for progress reports.
    """
    sumo = setup.sumo
    sumo_seed = stream("sumo", setup.seed, block).randrange(2**31)
    start_sumo(sumo, setup.net_file, sumo_seed, log_path,
               additional_xml(setup.driver, setup.user_vtype))
    mission_type = setup.user_vtype.vtype_id if setup.user_vtype else VTYPE_ID
    try:
        net = road_net(sumo)
        if not net.end_edges:
            raise ValueError(f"network file {setup.net_file} has no edge usable by passenger cars")
        trips, tail = block_trips(sumo, net, setup.seed, block_missions(block), setup.plan)
        last_release = trips[-1].depart_s
        limit = setup.duration_s if setup.duration_s > 0 else \
            min(MAX_DURATION_S, last_release + tail)
        background = background_trips(sumo, net, stream("background", setup.seed, block),
                                      setup.demand, limit)
        for trip in sorted(trips + background, key=lambda t: (t.depart_s, t.vehicle_id)):
            is_mission = trip.vehicle_id.startswith("m")
            insert(sumo, trip, net.car_lane[trip.edges[-1]] if is_mission else None,
                   mission_type if is_mission else VTYPE_ID)
        state = RunState({t.vehicle_id: t for t in trips},
                         needed=setup.wanted - len(before.missions))
        while state.pending() and sumo.simulation.getTime() < limit \
                and not state.have_needed():
            step(sumo, state)
            now = sumo.simulation.getTime()
            if setup.progress is not None and now % PROGRESS_EVERY_S == 0:
                kept = min(setup.wanted, len(before.missions) + len(state.finished))
                setup.progress(kept, setup.wanted, before.simulated_s + now)
        simulated = float(sumo.simulation.getTime())
    finally:
        sumo.close()
    return block_result(state, simulated)


def block_result(state: RunState, simulated: float) -> BlockResult:
    """The kept missions of a run, sorted by id, and its drop counts.

    A run stopped early (`RunState.have_needed`) returns and counts only the
    settled missions with the lowest ids: the later ones were not needed,
    and a run to the end might have kept or dropped them.
    """
    counted = state.prefix() if state.have_needed() else set(state.trips)
    kept = sorted((state.finished - state.harsh) & counted)
    teleported = len(state.teleported & counted)
    return BlockResult([mission_record(v, state.trips[v].edges, state.traces[v]) for v in kept],
                       teleported, len(counted) - len(state.finished & counted) - teleported,
                       len(state.harsh & counted), simulated)


def append_log(log_path: str, block: int, block_log: str) -> None:
    """Append one block's SUMO log to the request's log, under a heading line."""
    numbers = block_missions(block)
    with open(log_path, "a", encoding="utf-8") as out:
        out.write(f"# block {block}: missions m{numbers.start:05d}-m{numbers.stop - 1:05d}\n")
        with open(block_log, encoding="utf-8", errors="replace") as fh:
            out.write(fh.read())


def generate(network: str, seed: int, missions: int, demand: float = 1.0,
             duration_s: float = 0.0, log_path: str | None = None,
             repo_root: str | None = None, origin=None, via=None,
             destination=None, car_following=None, sigma=None, tau=None,
             accel=None, decel=None, routes=None, sumocfg=None, vehicle_ids=None,
             vtype_file=None, vtype_id=None, progress=None) -> dict:
    """Simulate `network` and return up to `missions` completed long trips at 1 Hz.

    Missions are simulated in blocks (FIRST_BLOCK_MISSIONS), each its own SUMO
    run, until `missions` have completed or a block completes none; the first
    `missions` by id are returned, so mission n is the same whatever `missions`.
    `origin`, `via` and `destination` (optional) make every mission start,
    pass and end at given places: `LON,LAT[,RADIUS_M]` strings (via:
    `;`-separated) or (lon, lat[, radius_m]) tuples (via: a list of them).
    See the module doc and sumo-networks/README.md for the demand model and the
    returned structure. `car_following` ("krauss" or "eidm") and the vType
    parameters `sigma`, `tau`, `accel`, `decel` set the driver of every
    vehicle; all None (default) keeps SUMO's default vehicle type. `progress`,
    if given, is called as progress(kept, missions, simulated_s) every
    PROGRESS_EVERY_S simulated seconds. Raises ValueError for unknown networks,
    impossible requests, driver values out of range and places that are
    malformed or outside the network.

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
    setup = Setup(import_libsumo(), net_file, seed, demand, duration_s, driver, user_vtype,
                  place_plan(origin, via, destination), progress, missions)
    if log_path is None:
        log_path = os.path.join(tempfile.gettempdir(), f"sumo_bridge-{os.getpid()}.log")
    open(log_path, "w", encoding="utf-8").close()
    total, runs = BlockResult(), 0
    while len(total.missions) < missions:
        fd, block_log = tempfile.mkstemp(prefix="sumo_bridge-block-", suffix=".log")
        os.close(fd)
        try:
            r = run_block(setup, runs, block_log, total)
        finally:
            append_log(log_path, runs, block_log)
            os.unlink(block_log)
        runs += 1
        total = BlockResult(total.missions + r.missions, total.teleported + r.teleported,
                            total.unfinished + r.unfinished,
                            total.hard_braking + r.hard_braking,
                            total.simulated_s + r.simulated_s)
        if not r.missions:
            break
    return {"network": name, "seed": seed, "dropped_teleported": total.teleported,
            "dropped_unfinished": total.unfinished, "dropped_hard_braking": total.hard_braking,
            "simulated_s": total.simulated_s, "runs": runs,
            "metadata": extra_metadata(name, driver, user_vtype),
            "missions": total.missions[:missions]}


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
            "dropped_hard_braking": len(harsh), "simulated_s": simulated, "runs": 1,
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
