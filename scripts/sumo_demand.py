"""The demand of a mission run: the car network, mission routes and background trips.

Used by scripts/sumo_bridge.py (which re-exports these names); see
sumo-networks/README.md, "Demand model".
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass

from sumo_places import PlacePlan, PlaceRouter, place_index

# Missions: target travel time drawn uniformly from this range (s) ...
MISSION_TARGET_S = (600.0, 2400.0)
# ... estimated as free-flow time / this factor (signals, turns, traffic; measured).
FREE_FLOW_SPEED_SHARE = 0.7
# One mission vehicle is released every MISSION_HEADWAY_S seconds.
MISSION_HEADWAY_S = 10.0
# Missions are simulated in blocks, each a SUMO run of its own: block b holds the
# missions FIRST_BLOCK_MISSIONS * (2^b - 1) ... FIRST_BLOCK_MISSIONS * (2^(b+1) - 1) - 1
# (16, 32, 64, ... missions). Nothing in a block depends on how many missions are
# wanted, so mission n of a seed is the same whatever the count; blocks are
# simulated, in order, until enough missions have completed.
FIRST_BLOCK_MISSIONS = 16
# Background traffic at demand = 1: vehicles inserted per hour per km of car lane.
BACKGROUND_VEH_PER_H_PER_LANE_KM = 20.0
# Background trips: accepted free-flow travel time range (s).
BACKGROUND_TRIP_S = (90.0, 600.0)
# Background traffic runs alone this long before a block's first mission departs (s):
# the longest background trip, after which the network carries its steady traffic.
WARM_UP_S = BACKGROUND_TRIP_S[1]
# Automatic duration of a block: its last mission release + this many seconds (capped
# at MAX_DURATION_S of scripts/sumo_bridge.py).
AUTO_TAIL_S = 3.0 * MISSION_TARGET_S[1]
# Missions through given places: the tail is at least this many times the longest
# mission's free-flow travel time.
AUTO_TAIL_FREE_FLOW_FACTOR = 3.0
# Edges shorter than this are not used as origin or destination (m).
MIN_END_EDGE_M = 30.0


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


def block_missions(block: int) -> range:
    """Numbers of the missions of a block (see FIRST_BLOCK_MISSIONS)."""
    first = FIRST_BLOCK_MISSIONS * (2**block - 1)
    return range(first, first + FIRST_BLOCK_MISSIONS * 2**block)


def stream(kind: str, seed: int, n: int) -> random.Random:
    """The random generator of mission n ("mission") or of block n ("background", "sumo").

    Each is seeded from its own text, so no draw depends on another mission or block.
    """
    return random.Random(f"{kind}/{seed}/{n}")


def mission_trip(n: int, slot: int, edges: list[str], net: RoadNet, rng: random.Random) -> Trip:
    """Mission n, the slot-th of its block, on `edges`: released WARM_UP_S + slot *
    MISSION_HEADWAY_S after the block's start, random end positions."""
    first, last = net.lengths[edges[0]], net.lengths[edges[-1]]
    return Trip(f"m{n:05d}", edges, WARM_UP_S + slot * MISSION_HEADWAY_S,
                rng.uniform(0.1, 0.4) * first, rng.uniform(0.5, 0.9) * last)


def block_trips(sumo, net: RoadNet, seed: int, numbers: range,
                plan: PlacePlan) -> tuple[list[Trip], float]:
    """The mission trips of a block, each drawn from its own stream; also the tail of
    the automatic duration (AUTO_TAIL_S, or more for long routes through places).

    Without places a route is a random chain (`mission_route`) of a target time drawn
    from MISSION_TARGET_S; with places, the plan's fastest chain (`PlaceRouter`).
    """
    router = None
    if plan.given():
        index = place_index(sumo, {e: net.car_lane[e] for e in net.core_edges})
        router = PlaceRouter(sumo, index, plan, net.end_edges, net.core_edges,
                             lambda a, b: find_route(sumo, a, b))
    trips, tail = [], AUTO_TAIL_S
    for n in numbers:
        rng = stream("mission", seed, n)
        if router is None:
            edges = mission_route(sumo, net, rng, rng.uniform(*MISSION_TARGET_S))
        else:
            edges, free_flow_s = router.route(rng)
            tail = max(tail, AUTO_TAIL_FREE_FLOW_FACTOR * free_flow_s)
        trips.append(mission_trip(n, n - numbers.start, edges, net, rng))
    return trips, tail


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
