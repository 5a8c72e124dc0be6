"""Missions from a user's own SUMO demand: route files or a SUMO configuration.

`generate(..., routes=[...])` or `generate(..., sumocfg=...)` in
scripts/sumo_bridge.py runs the user's demand instead of the built-in one (no
background traffic is added) and records, at 1 Hz from departure to arrival,
the vehicles the selection picks: every vehicle by default, those of
`vehicle_ids` (a flow's id picks all its vehicles) and/or of the vType
`vtype_id` defined in the files. With a user vType file (`--vtype FILE`) the
selected vehicles, trips and flows are given that type (copies of the route
files with their `type` set are simulated). The files are checked first
(scripts/sumo_routes.py). With a configuration, SUMO is started with it
(`-c`), so its other options hold, except those the run sets: step length
1 s, seed, log, no GUI options, `--random false`.

A trace ends where SUMO removes the vehicle (its arrivalPos, at the speed it
has then, unless the route file brings it to a stop): no stop is added.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

from sumo_routes import Selection, net_edges, read_demand, read_sumocfg, select
from sumo_trace import Trace

# Without a duration and without an <end> in the configuration, the run stops at
# begin + this many seconds (or earlier, when no vehicle is left).
OWN_MAX_DURATION_S = 6.0 * 3600.0


@dataclass
class OwnDemand:
    """A user's demand, checked: network, files, time window and the mission selection."""
    name: str
    net_file: Path
    config: Path | None
    route_files: list[Path]
    additional_files: list[Path]
    begin_s: float
    end_s: float | None
    selection: Selection
    source: str                              # `# demand:` text: files by name

    def limit_s(self, duration_s: float) -> float:
        """Simulation time at which the run stops at the latest."""
        if duration_s > 0:
            return self.begin_s + duration_s
        return self.end_s if self.end_s is not None else self.begin_s + OWN_MAX_DURATION_S


def own_demand(network, resolve, routes, sumocfg, vehicle_ids, vtype_id) -> OwnDemand:
    """Read and check the user's files.

    The network is `network` (with `routes`) or the configuration's net-file,
    `resolve(text) -> (name, path)` finds it.
    """
    if sumocfg and (network or routes):
        raise ValueError(f"SUMO configuration {sumocfg} names the network and the route files: "
                         f"leave network and routes out")
    if not sumocfg and not network:
        raise ValueError("route files need the network they run on")
    cfg = read_sumocfg(Path(sumocfg)) if sumocfg else None
    name, net_file = resolve(str(cfg.net_file) if cfg else network)
    route_files = cfg.route_files if cfg else [Path(r) for r in routes]
    if not route_files:
        raise ValueError(f"SUMO configuration {sumocfg} names no <route-files>: missions come "
                         f"from its vehicles")
    additional = cfg.additional_files if cfg else []
    demand = read_demand(route_files, additional, net_edges(net_file), net_file.name)
    selection = select(demand, vehicle_ids, vtype_id)
    source = (f"sumocfg {Path(sumocfg).name}" if cfg else
              "routes " + ", ".join(p.name for p in route_files))
    return OwnDemand(name, net_file, cfg.path if cfg else None, route_files, additional,
                     cfg.begin_s if cfg else 0.0, cfg.end_s if cfg else None, selection, source)


def retyped_routes(own: OwnDemand, vtype_id: str, work: Path) -> list[Path]:
    """Copies of the route files in which the selected vehicles, trips and flows have `vtype_id`."""
    out = []
    for k, path in enumerate(own.route_files):
        tree = ET.parse(path)
        for elem in tree.getroot():
            if elem.tag in ("vehicle", "trip", "flow") and (
                    own.selection.ids is None or elem.get("id") in own.selection.ids):
                elem.set("type", vtype_id)
        copy = work / f"routes{k}.rou.xml"
        tree.write(copy, encoding="UTF-8", xml_declaration=True)
        out.append(copy)
    return out


def own_sumo_extra(own: OwnDemand, work: Path, additional: str | None,
                   user_vtype_id: str | None) -> list[str]:
    """SUMO arguments after `-n NET`: the configuration, route and additional files."""
    routes = retyped_routes(own, user_vtype_id, work) if user_vtype_id else own.route_files
    adds = list(own.additional_files)
    if additional is not None:
        vtypes = work / "vtypes.add.xml"
        vtypes.write_text(additional, encoding="utf-8")
        adds.append(vtypes)
    args = ["-c", str(own.config)] if own.config else []
    args += ["-r", ",".join(str(p) for p in routes)]
    if adds:
        args += ["-a", ",".join(str(p) for p in adds)]
    return args + ["--begin", f"{own.begin_s:g}", "--random", "false"]


@dataclass
class OwnState:
    """The recorded vehicles of a run on a user's demand."""
    traces: dict[str, Trace] = field(default_factory=dict)
    routes: dict[str, list[str]] = field(default_factory=dict)
    finished: set = field(default_factory=set)
    teleported: set = field(default_factory=set)


def record_own(sumo, selection: Selection, limit_s: float) -> OwnState:
    """Simulate until no vehicle is left or `limit_s`; record the selected vehicles at 1 Hz."""
    state = OwnState()
    while sumo.simulation.getMinExpectedNumber() > 0 and sumo.simulation.getTime() < limit_s:
        sumo.simulationStep()
        now = sumo.simulation.getTime()
        for vid in sumo.simulation.getStartingTeleportIDList():
            if vid in state.traces:
                state.teleported.add(vid)
        for vid in sumo.simulation.getArrivedIDList():
            if vid in state.traces and vid not in state.teleported:
                state.finished.add(vid)
        for vid in sumo.simulation.getDepartedIDList():
            if selection.matches(vid, sumo.vehicle.getTypeID(vid)):
                state.traces[vid] = Trace(depart_s=now)
                state.routes[vid] = list(sumo.vehicle.getRoute(vid))
        for vid, trace in state.traces.items():
            if vid not in state.finished and vid not in state.teleported:
                trace.sample(sumo, vid, now)
    return state


def check_missions(missions) -> None:
    """`missions` with a user's demand: 0 (every selected vehicle) or a positive integer."""
    if isinstance(missions, bool) or not isinstance(missions, int) or missions < 0:
        raise ValueError(f"missions must be 0 (every selected vehicle) or a positive integer, "
                         f"got {missions!r}")


def check_unique_ids(vehicle_ids: list[str]) -> None:
    """ValueError when two vehicle ids give the same mission id (file name)."""
    seen: dict[str, str] = {}
    for vid in vehicle_ids:
        key = re.sub(r"[^A-Za-z0-9_.-]", "_", vid)
        if key in seen:
            raise ValueError(f"vehicles {seen[key]!r} and {vid!r} give the same mission id "
                             f"(characters outside [A-Za-z0-9_.-] become '_'); rename one")
        seen[key] = vid


def simulated_s(sumo, own: OwnDemand) -> float:
    """Simulated time of the run in s."""
    return max(0.0, float(sumo.simulation.getTime()) - own.begin_s)
