"""Places on a SUMO network: parse `LON,LAT[,RADIUS_M]`, find the car edges near them,
and chain shortest routes through them.

Used by scripts/sumo_bridge.py for missions through given places
(`--from`, `--via`, `--to`); see sumo-networks/README.md, "Missions through
given places".
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass

# Highest accepted radius around a place (m): larger draws are no longer "near".
MAX_RADIUS_M = 20000.0


@dataclass(frozen=True)
class Place:
    """A WGS 84 position and the radius (m) within which an edge may be drawn (0 = nearest)."""
    lon: float
    lat: float
    radius_m: float = 0.0

    def text(self) -> str:
        """The place as written on the command line."""
        base = f"{self.lon:g},{self.lat:g}"
        return f"{base},{self.radius_m:g}" if self.radius_m > 0 else base


def check_place(lon, lat, radius_m, what: str, text: str) -> Place:
    """Validate the numbers of a place; ValueError naming `what` and `text` otherwise."""
    vals = (lon, lat, radius_m)
    if any(isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v)
           for v in vals):
        raise ValueError(f"{what} {text!r}: longitude, latitude and radius must be finite numbers")
    if not (-180.0 <= lon <= 180.0 and -90.0 <= lat <= 90.0):
        raise ValueError(f"{what} {text!r}: expected LON,LAT with longitude in [-180, 180] and "
                         f"latitude in [-90, 90] (degrees, WGS 84), got lon {lon:g}, lat {lat:g}")
    if not 0.0 <= radius_m <= MAX_RADIUS_M:
        raise ValueError(f"{what} {text!r}: radius {radius_m:g} m is outside [0, {MAX_RADIUS_M:g}]")
    return Place(float(lon), float(lat), float(radius_m))


def parse_place(text: str, what: str) -> Place:
    """Parse `LON,LAT` or `LON,LAT,RADIUS_M` (degrees WGS 84, metres)."""
    parts = [p.strip() for p in text.split(",")]
    if len(parts) not in (2, 3):
        raise ValueError(f"{what} {text!r}: expected LON,LAT or LON,LAT,RADIUS_M")
    try:
        nums = [float(p) for p in parts]
    except ValueError:
        raise ValueError(f"{what} {text!r}: expected numbers in LON,LAT[,RADIUS_M]") from None
    return check_place(nums[0], nums[1], nums[2] if len(nums) == 3 else 0.0, what, text)


def parse_places(text: str, what: str) -> list[Place]:
    """Parse `;`-separated places; an empty item is an error."""
    items = text.split(";")
    if any(not item.strip() for item in items):
        raise ValueError(f"{what} {text!r}: empty place; separate places with ';' as in "
                         f"'LON,LAT;LON,LAT'")
    return [parse_place(item, what) for item in items]


def as_place(value, what: str) -> Place:
    """A Place from a Place, a `LON,LAT[,R]` string or a (lon, lat[, radius_m]) sequence."""
    if isinstance(value, Place):
        return check_place(value.lon, value.lat, value.radius_m, what, value.text())
    if isinstance(value, str):
        return parse_place(value, what)
    if isinstance(value, (tuple, list)) and len(value) in (2, 3):
        return check_place(value[0], value[1], value[2] if len(value) == 3 else 0.0, what,
                           ",".join(str(v) for v in value))
    raise ValueError(f"{what} {value!r}: expected 'LON,LAT[,RADIUS_M]' or (lon, lat[, radius_m])")


def as_places(value, what: str) -> list[Place]:
    """Places from a `;`-separated string or a sequence of places (None = none)."""
    if value is None:
        return []
    if isinstance(value, str):
        return parse_places(value, what)
    return [as_place(v, what) for v in value]


# --------------------------------------------------------------------------- geometry

def point_polyline_distance(x: float, y: float, line: list[tuple[float, float]]) -> float:
    """Horizontal distance from (x, y) to the polyline `line` (m)."""
    best = math.inf
    for (ax, ay), (bx, by) in zip(line, line[1:]):
        dx, dy = bx - ax, by - ay
        den = dx * dx + dy * dy
        t = 0.0 if den == 0.0 else min(1.0, max(0.0, ((x - ax) * dx + (y - ay) * dy) / den))
        best = min(best, math.hypot(x - ax - t * dx, y - ay - t * dy))
    return best


@dataclass
class PlaceIndex:
    """2-D shapes and end junctions of the car edges, and the network's extent."""
    shapes: dict[str, list[tuple[float, float]]]
    opposite: dict[str, list[str]]          # edge -> edges running between the same junctions, reversed
    bounds: tuple[float, float, float, float]  # xmin, ymin, xmax, ymax


def place_index(sumo, car_lane: dict[str, int]) -> PlaceIndex:
    """Index the car edges (`edge -> index of its car lane`) of the running simulation."""
    shapes, ends = {}, {}
    for edge in sorted(car_lane):
        shapes[edge] = [(p[0], p[1]) for p in sumo.lane.getShape(f"{edge}_{car_lane[edge]}")]
        ends[edge] = (sumo.edge.getFromJunction(edge), sumo.edge.getToJunction(edge))
    by_ends: dict[tuple, list[str]] = {}
    for edge, fe in ends.items():
        by_ends.setdefault(fe, []).append(edge)
    opposite = {e: by_ends.get((t, f), []) for e, (f, t) in ends.items()}
    (xmin, ymin), (xmax, ymax) = sumo.simulation.getNetBoundary()
    return PlaceIndex(shapes, opposite, (xmin, ymin, xmax, ymax))


def place_xy(sumo, index: PlaceIndex, place: Place, what: str) -> tuple[float, float]:
    """Network coordinates of a place; ValueError when it lies outside the network's extent."""
    x, y = sumo.simulation.convertGeo(place.lon, place.lat, True)
    xmin, ymin, xmax, ymax = index.bounds
    if not (xmin <= x <= xmax and ymin <= y <= ymax):
        lon0, lat0 = sumo.simulation.convertGeo(xmin, ymin)
        lon1, lat1 = sumo.simulation.convertGeo(xmax, ymax)
        raise ValueError(f"{what} {place.text()!r} is outside the network: its roads span "
                         f"longitude {lon0:.4f} to {lon1:.4f} and latitude {lat0:.4f} to {lat1:.4f}")
    return x, y


def pick_edge(dist: dict[str, float], place: Place, rng: random.Random) -> str:
    """The edge a route uses at a place, from the distances of the eligible edges to it.

    Radius 0: the nearest edge (ties: smallest id). Radius r > 0: one edge
    drawn uniformly among those within r (within the nearest edge's distance
    when that is larger), in id order.
    """
    nearest = min(dist, key=lambda e: (dist[e], e))
    if place.radius_m <= 0:
        return nearest
    reach = max(place.radius_m, dist[nearest])
    return rng.choice(sorted(e for e, d in dist.items() if d <= reach))


def cheapest_chain(find_route, layers: list[list[str]]) -> tuple[float, list[str], int, float]:
    """Fastest route through one edge of every layer, in order (dynamic programming).

    `find_route(a, b)` returns (edges, travel time) of the fastest route a -> b,
    ([], inf) when there is none. Returns (travel time, route, index in the
    route where the last leg starts, travel time before the last leg);
    ValueError when some layer cannot be reached.
    """
    best = {e: (0.0, [e], 0, 0.0) for e in layers[0]}
    for k, layer in enumerate(layers[1:], start=1):
        nxt = {}
        for e in layer:
            for p, (cost, route, _, _) in sorted(best.items()):
                leg, leg_s = ([e], 0.0) if p == e else find_route(p, e)
                if leg and (e not in nxt or cost + leg_s < nxt[e][0]):
                    nxt[e] = (cost + leg_s, route + leg[1:], len(route) - 1, cost)
        if not nxt:
            raise ValueError(f"no car route reaches place {k + 1} of the chain "
                             f"(edges {layer}) from the places before it")
        best = nxt
    return min(best.values(), key=lambda v: (v[0], v[1]))


# --------------------------------------------------------------------------- routes

@dataclass
class PlacePlan:
    """Where missions start, pass and end (None: a random edge)."""
    origin: Place | None
    via: list[Place]
    destination: Place | None

    def given(self) -> bool:
        """True when any place is given (otherwise missions are random chains)."""
        return self.origin is not None or bool(self.via) or self.destination is not None

    def labelled(self) -> list[tuple[str, Place | None]]:
        """(option name, place) of the origin, the vias in order and the destination."""
        return ([("from", self.origin)] + [("via", v) for v in self.via]
                + [("to", self.destination)])


def place_plan(origin, via, destination) -> PlacePlan:
    """Validated PlacePlan from strings, tuples or Places (see `as_place`)."""
    return PlacePlan(None if origin is None else as_place(origin, "from"),
                     as_places(via, "via"),
                     None if destination is None else as_place(destination, "to"))


class PlaceRouter:
    """Mission routes through the places of a plan on the running simulation.

    A mission's route is the fastest chain origin -> via 1 -> ... -> destination,
    where each place offers the edge `pick_edge` chooses and its opposite
    direction(s); origin and destination are car edges usable as mission ends
    (`ends`), vias any car edge of the network's strongly connected part
    (`core`). When the destination edge already occurs earlier in the route,
    the nearest end edge to the destination that the route does not use yet is
    taken instead, so the final stop is unambiguous.
    """

    def __init__(self, sumo, index: PlaceIndex, plan: PlacePlan, ends: list[str],
                 core: list[str], find_route):
        self.index, self.plan, self.find_route = index, plan, find_route
        self.ends, self.core = ends, core
        self.dist: dict[tuple[int, str], dict[str, float]] = {}
        self.xy = {k: place_xy(sumo, index, place, what)
                   for k, (what, place) in enumerate(plan.labelled()) if place is not None}

    def distances(self, k: int, kind: str) -> dict[str, float]:
        """Distance of every eligible edge (`kind` 'end' or 'core') to place k."""
        if (k, kind) not in self.dist:
            edges = self.ends if kind == "end" else self.core
            self.dist[(k, kind)] = {e: point_polyline_distance(*self.xy[k], self.index.shapes[e])
                                    for e in edges}
        return self.dist[(k, kind)]

    def layer(self, k: int, place: Place | None, kind: str, rng: random.Random) -> list[str]:
        """The edge chosen for place k and its opposite directions that are eligible."""
        if place is None:
            return [rng.choice(self.ends)]
        dist = self.distances(k, kind)
        pick = pick_edge(dist, place, rng)
        return [pick] + [e for e in self.index.opposite.get(pick, []) if e in dist and e != pick]

    def route(self, rng: random.Random) -> tuple[list[str], float]:
        """One mission's route and its free-flow travel time (s)."""
        places = self.plan.labelled()
        last = len(places) - 1
        layers = [self.layer(k, p, "end" if k in (0, last) else "core", rng)
                  for k, (_, p) in enumerate(places)]
        cost, route, last_leg, head_s = cheapest_chain(self.find_route, layers)
        if route[-1] in route[:-1]:
            route, cost = self.unique_end(route[:last_leg + 1], head_s, route[-1], last)
        return route, cost

    def unique_end(self, prefix: list[str], head_s: float, end: str,
                   last: int) -> tuple[list[str], float]:
        """Route prefix + the fastest leg to the end edge nearest to `end`'s place
        (the destination, or the drawn edge) that the prefix does not use."""
        if self.plan.destination is not None:
            dist = self.distances(last, "end")
        else:
            mid = self.index.shapes[end][len(self.index.shapes[end]) // 2]
            dist = {e: point_polyline_distance(*mid, self.index.shapes[e]) for e in self.ends}
        used = set(prefix)
        for alt in sorted((e for e in dist if e not in used), key=lambda e: (dist[e], e))[:50]:
            leg, leg_s = self.find_route(prefix[-1], alt)
            if leg:
                return prefix + leg[1:], head_s + leg_s
        raise ValueError(f"no end edge near the destination is reachable without reusing "
                         f"an edge of the route (last edge {end})")
