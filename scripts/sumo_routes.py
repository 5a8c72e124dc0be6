"""A user's own SUMO demand: configuration, route and additional files, read and checked.

`h2hev cycles generate --routes FILE` / `--sumocfg FILE` (scripts/sumo_own.py)
reads them here before SUMO starts, because SUMO drops a vehicle whose route
names an unknown edge, or a flow out of departure order, with at most a
warning. Every error names the file and the line of the element:

- files that are missing or not well-formed XML, or whose root is not
  `<routes>`/`<additional>` (`<configuration>` for a configuration);
- a configuration without `<net-file>`, or naming files that do not exist;
- edges not in the network (route `edges`, `from`/`to`/`via` of vehicles,
  trips and flows, `edge`/`lane` of stops), routes and vTypes that are
  referenced but not defined, ids defined twice, vehicles without a route;
- top-level vehicles, trips, flows and persons out of departure order.
"""

from __future__ import annotations

import gzip
from dataclasses import dataclass, field
from pathlib import Path
from xml.parsers import expat

DEPARTING = ("vehicle", "trip", "flow")
# Types and routes SUMO defines itself.
BUILTIN_VTYPES = {"DEFAULT_VEHTYPE", "DEFAULT_PEDTYPE", "DEFAULT_BIKETYPE",
                  "DEFAULT_CONTAINERTYPE", "DEFAULT_TAXITYPE", "DEFAULT_RAILTYPE"}
# Attributes that give a vehicle its way without a route element.
ROUTING_ATTRS = ("route", "from", "to", "fromTaz", "toTaz", "fromJunction", "toJunction",
                 "fromXY", "toXY", "fromLonLat", "toLonLat")
CONFIG_ROOTS = ("configuration", "sumoConfiguration")
DEMAND_ROOTS = ("routes", "additional")


@dataclass(frozen=True)
class At:
    """Where an element is: file and line."""
    file: Path
    line: int

    def __str__(self) -> str:
        return f"{self.file} line {self.line}"


def scan(path: Path, what: str, on_start) -> None:
    """Stream an XML file (gunzipped for *.gz), calling on_start(tag, attrs, at, depth).

    ValueError names the file (as `what`) when it is missing or not well-formed.
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{what} {path} not found")
    parser = expat.ParserCreate()
    depth = [0]

    def start(tag, attrs):
        on_start(tag, attrs, At(path, parser.CurrentLineNumber), depth[0])
        depth[0] += 1

    def end(_tag):
        depth[0] -= 1

    parser.StartElementHandler, parser.EndElementHandler = start, end
    try:
        with (gzip.open(path, "rb") if path.name.endswith(".gz") else open(path, "rb")) as fh:
            parser.ParseFile(fh)
    except expat.ExpatError as exc:
        raise ValueError(f"{what} {path} line {exc.lineno}, column {exc.offset + 1}: not "
                         f"well-formed XML ({expat.ErrorString(exc.code)})") from None
    except (gzip.BadGzipFile, EOFError) as exc:
        raise ValueError(f"{what} {path}: not a readable gzip file ({exc})") from None


def check_root(tag: str, at: At, what: str, roots: tuple[str, ...]) -> None:
    """ValueError unless the root element is one of `roots`."""
    if tag not in roots:
        raise ValueError(f"{what} {at.file}: root element <{tag}>, expected "
                         f"{' or '.join(f'<{r}>' for r in roots)}")


def net_edges(net_file: Path) -> set[str]:
    """Ids of the network's normal (non-internal) edges."""
    edges: set[str] = set()

    def on_start(tag, attrs, at, depth):
        if depth == 0:
            check_root(tag, at, "network file", ("net",))
        elif depth == 1 and tag == "edge" and attrs.get("function", "normal") != "internal":
            edges.add(attrs["id"])

    scan(net_file, "network file", on_start)
    return edges


@dataclass
class Config:
    """What a SUMO configuration names (paths resolved against its folder)."""
    path: Path
    net_file: Path | None = None
    route_files: list[Path] = field(default_factory=list)
    additional_files: list[Path] = field(default_factory=list)
    begin_s: float = 0.0
    end_s: float | None = None


def read_sumocfg(path: Path) -> Config:
    """Read `<net-file>`, `<route-files>`, `<additional-files>`, `<begin>` and `<end>`."""
    cfg = Config(Path(path))
    what = "SUMO configuration"

    def files(value: str, at: At, tag: str) -> list[Path]:
        out = [(cfg.path.parent / v.strip()) for v in value.split(",") if v.strip()]
        for p in out:
            if not p.is_file():
                raise ValueError(f"{what} {at}: <{tag}> names {p}, which is not found")
        return out

    def seconds(value: str, at: At, tag: str) -> float:
        try:
            return float(value)
        except ValueError:
            raise ValueError(f"{what} {at}: <{tag} value={value!r}> is not a number of "
                             f"seconds") from None

    def on_start(tag, attrs, at, depth):
        if depth == 0:
            check_root(tag, at, what, CONFIG_ROOTS)
        value = attrs.get("value")
        if value is None:
            return
        if tag == "net-file":
            nets = files(value, at, tag)
            cfg.net_file = nets[0] if nets else None
        elif tag == "route-files":
            cfg.route_files = files(value, at, tag)
        elif tag == "additional-files":
            cfg.additional_files = files(value, at, tag)
        elif tag == "begin":
            cfg.begin_s = seconds(value, at, tag)
        elif tag == "end":
            cfg.end_s = seconds(value, at, tag)

    scan(cfg.path, what, on_start)
    if cfg.net_file is None:
        raise ValueError(f"{what} {cfg.path} has no <net-file value=\"...\"/> (in <input>): "
                         f"name the network there")
    return cfg


@dataclass
class Entry:
    """A vehicle, trip or flow of the demand."""
    kind: str
    vtype: str
    at: At


@dataclass
class Demand:
    """The definitions of the route and additional files and their references."""
    entries: dict[str, Entry] = field(default_factory=dict)
    routes: dict[str, At] = field(default_factory=dict)
    vtypes: dict[str, At] = field(default_factory=dict)
    route_refs: list[tuple[str, str, At]] = field(default_factory=list)
    vtype_refs: list[tuple[str, str, At]] = field(default_factory=list)

    def flows(self) -> set[str]:
        """Ids of the flows (their vehicles are `<flow id>.<n>`)."""
        return {i for i, e in self.entries.items() if e.kind == "flow"}


class DemandReader:
    """Collects a Demand from files, checking edges against the network as it goes."""

    def __init__(self, edges: set[str], net_name: str):
        self.edges, self.net_name = edges, net_name
        self.demand = Demand()
        self.parent: tuple[str, str, At] | None = None   # the open vehicle/trip/flow
        self.routed: dict[str, bool] = {}
        self.last: tuple[float, str, str, At] | None = None

    def read(self, path: Path, what: str) -> None:
        """Read one route (or additional) file."""
        self.last = None
        scan(path, what, lambda tag, attrs, at, depth: self.element(tag, attrs, at, depth, what))

    def check_edges(self, names, tag: str, ident: str, at: At) -> None:
        """ValueError naming the first element whose edges are not all in the network."""
        unknown = [e for e in names if e not in self.edges]
        if unknown:
            more = f" (and {len(unknown) - 1} more unknown edges)" if len(unknown) > 1 else ""
            raise ValueError(f"{at}: <{tag} id={ident!r}> names edge {unknown[0]!r}, which is "
                             f"not in the network {self.net_name}{more}")

    def define(self, table: dict, ident: str, tag: str, at: At) -> None:
        """Record an id; ValueError when it is defined twice."""
        if not ident:
            raise ValueError(f"{at}: <{tag}> has no id")
        if ident in table:
            raise ValueError(f"{at}: <{tag} id={ident!r}> is defined twice (first at "
                             f"{table[ident]})")
        table[ident] = at

    def element(self, tag: str, attrs: dict, at: At, depth: int, what: str) -> None:
        """Handle one start tag."""
        if depth == 0:
            check_root(tag, at, what, DEMAND_ROOTS)
            return
        ident = attrs.get("id", "")
        if depth == 1:
            self.parent = None
        if tag in ("vType", "vTypeDistribution") and depth == 1:
            self.define(self.demand.vtypes, ident, tag, at)
        elif tag == "route":
            self.check_edges(attrs.get("edges", "").split(), tag, ident or "(nested)", at)
            if self.parent:
                self.routed[self.parent[1]] = True
            elif ident or depth == 1:  # top level, or in a routeDistribution
                self.define(self.demand.routes, ident, tag, at)
        elif tag == "routeDistribution" and depth == 1:
            self.define(self.demand.routes, ident, tag, at)
        elif tag in DEPARTING and depth == 1:
            self.departing(tag, attrs, ident, at)
        elif tag == "stop":
            lane = attrs.get("lane", "")
            edge = attrs.get("edge") or (lane.rsplit("_", 1)[0] if lane else "")
            if edge:
                self.check_edges([edge], tag, ident or "(stop)", at)
        if depth == 1 and tag in (*DEPARTING, "person", "container"):
            self.check_order(tag, ident, attrs.get("begin" if tag == "flow" else "depart"), at)

    def departing(self, tag: str, attrs: dict, ident: str, at: At) -> None:
        """A vehicle, trip or flow: its edges, route and type references."""
        if not ident:
            raise ValueError(f"{at}: <{tag}> has no id")
        if ident in self.demand.entries:
            raise ValueError(f"{at}: <{tag} id={ident!r}> is defined twice (first at "
                             f"{self.demand.entries[ident].at})")
        names = [attrs[k] for k in ("from", "to") if k in attrs] + attrs.get("via", "").split()
        self.check_edges(names, tag, ident, at)
        vtype = attrs.get("type", "DEFAULT_VEHTYPE")
        self.demand.entries[ident] = Entry(tag, vtype, at)
        self.demand.vtype_refs.append((vtype, ident, at))
        if "route" in attrs:
            self.demand.route_refs.append((attrs["route"], ident, at))
        self.routed[ident] = any(k in attrs for k in ROUTING_ATTRS)
        self.parent = (tag, ident, at)

    def check_order(self, tag: str, ident: str, when: str | None, at: At) -> None:
        """ValueError when a top-level element departs before the one above it."""
        try:
            t = float(when) if when is not None else 0.0
        except ValueError:
            return  # "triggered", "now", h:m:s: not checked
        if self.last and t < self.last[0]:
            prev_t, prev_tag, prev_id, prev_at = self.last
            raise ValueError(f"{at}: <{tag} id={ident!r}> departs at {t:g} s, before <{prev_tag} "
                             f"id={prev_id!r}> (line {prev_at.line}, {prev_t:g} s); SUMO ignores "
                             f"elements out of departure order: sort the file by departure time")
        self.last = (t, tag, ident, at)

    def finish(self, files: list[Path]) -> Demand:
        """Check references and routes; return the demand of `files`."""
        d = self.demand
        for ref, ident, at in d.route_refs:
            if ref not in d.routes:
                raise ValueError(f"{at}: <{d.entries[ident].kind} id={ident!r}> uses route "
                                 f"{ref!r}, which no route or additional file defines")
        for ref, ident, at in d.vtype_refs:
            if ref not in d.vtypes and ref not in BUILTIN_VTYPES:
                raise ValueError(f"{at}: <{d.entries[ident].kind} id={ident!r}> has type {ref!r}, "
                                 f"which no route or additional file defines")
        for ident, entry in d.entries.items():
            if not self.routed.get(ident):
                raise ValueError(f"{entry.at}: <{entry.kind} id={ident!r}> has no route: give "
                                 f"route=\"...\", a nested <route edges=\"...\"/>, or from/to")
        if not d.entries:
            raise ValueError(f"{', '.join(str(f) for f in files)}: no vehicle, trip or flow")
        return d


def read_demand(route_files: list[Path], additional_files: list[Path], edges: set[str],
                net_name: str) -> Demand:
    """Read and check the route files (and the route and vType definitions of additional files)."""
    reader = DemandReader(edges, net_name)
    for path in additional_files:
        reader.read(path, "additional file")
    for path in route_files:
        reader.read(path, "route file")
    return reader.finish(route_files)


@dataclass(frozen=True)
class Selection:
    """Which vehicles become missions: by id (a flow id selects its vehicles) and by vType."""
    ids: frozenset[str] | None
    vtype: str | None
    flows: frozenset[str]

    def matches(self, vehicle_id: str, vtype: str) -> bool:
        """True for a vehicle to record (`vtype`: its type in the simulation)."""
        if self.ids is not None and vehicle_id not in self.ids:
            flow = vehicle_id.rsplit(".", 1)[0]
            if flow not in self.flows or flow not in self.ids:
                return False
        return self.vtype is None or vtype == self.vtype

    def selects(self, ident: str, entry: Entry) -> bool:
        """True for a vehicle, trip or flow of the files whose vehicles are recorded."""
        return (self.ids is None or ident in self.ids) and \
            (self.vtype is None or entry.vtype == self.vtype)


def select(demand: Demand, vehicle_ids, vtype_id: str | None) -> Selection:
    """The Selection of `vehicle_ids` (None: every vehicle) and `vtype_id`; ValueError if empty."""
    known = sorted(demand.entries)
    ids = None if not vehicle_ids else frozenset(vehicle_ids)
    if ids is not None:
        unknown = sorted(ids - set(known))
        if unknown:
            raise ValueError(f"vehicle id(s) {', '.join(unknown)} not in the route files, which "
                             f"define {len(known)} vehicles, trips and flows: "
                             f"{', '.join(known[:10])}{', ...' if len(known) > 10 else ''}")
    if vtype_id is not None and vtype_id not in demand.vtypes:
        raise ValueError(f"vType {vtype_id!r} is not defined in the route or additional files "
                         f"(they define {', '.join(sorted(demand.vtypes)) or 'none'})")
    sel = Selection(ids, vtype_id, frozenset(demand.flows()))
    if not any(sel.selects(i, e) for i, e in demand.entries.items()):
        raise ValueError(f"no vehicle of the route files has vType {vtype_id!r}"
                         + (f" among {', '.join(sorted(ids))}" if ids else ""))
    return sel
