"""Lane heights of a built SUMO network from its edited edge centrelines.

netconvert shifts z along lanes when it offsets them from the edge centreline
and cuts them at junctions; scripts/build_networks.py re-sets every lane's
heights from its edge's centreline and interpolates the internal (junction)
lanes between the lanes they connect.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET


def parse_shape(shape: str) -> list[list[float]]:
    """Parse a SUMO shape string into [[x, y, z], ...] (z = 0 when 2-D)."""
    pts = []
    for tok in shape.split():
        c = [float(v) for v in tok.split(",")]
        pts.append(c if len(c) == 3 else [c[0], c[1], 0.0])
    return pts


def format_shape(pts: list[list[float]]) -> str:
    """Format [[x, y, z], ...] as a SUMO shape string with 2 decimals."""
    return " ".join(f"{x:.2f},{y:.2f},{z:.2f}" for x, y, z in pts)


def z_on_polyline(x: float, y: float, line: list[list[float]]) -> float:
    """z of the point of `line` nearest to (x, y) in the horizontal plane."""
    best_d2, best_z = math.inf, line[0][2]
    for a, b in zip(line, line[1:]):
        dx, dy = b[0] - a[0], b[1] - a[1]
        den = dx * dx + dy * dy
        t = 0.0 if den == 0.0 else min(1.0, max(0.0, ((x - a[0]) * dx + (y - a[1]) * dy) / den))
        px, py = a[0] + t * dx, a[1] + t * dy
        d2 = (x - px) ** 2 + (y - py) ** 2
        if d2 < best_d2:
            best_d2, best_z = d2, a[2] + t * (b[2] - a[2])
    return best_z


def internal_chains(root: ET.Element) -> list[tuple[str, list[str], str]]:
    """(incoming lane, [internal lanes...], outgoing lane) for every connection."""
    onward = {}
    for c in root.iter("connection"):
        if c.get("from").startswith(":"):
            onward[f"{c.get('from')}_{c.get('fromLane')}"] = c
    chains = []
    for c in root.iter("connection"):
        if c.get("from").startswith(":") or not c.get("via"):
            continue
        chain, cur = [c.get("via")], onward.get(c.get("via"))
        while cur is not None and cur.get("via"):
            chain.append(cur.get("via"))
            cur = onward.get(cur.get("via"))
        chains.append((f"{c.get('from')}_{c.get('fromLane')}", chain,
                       f"{c.get('to')}_{c.get('toLane')}"))
    return chains


def relevel_chain(lanes: dict[str, ET.Element], z0: float, z1: float, chain: list[str]) -> None:
    """Set z along a chain of internal lanes linearly (in length) from z0 to z1."""
    shapes = [parse_shape(lanes[lid].get("shape")) for lid in chain]
    total = sum(math.dist(a[:2], b[:2]) for pts in shapes for a, b in zip(pts, pts[1:]))
    acc = 0.0
    for lid, pts in zip(chain, shapes):
        out = []
        for k, p in enumerate(pts):
            if k > 0:
                acc += math.dist(pts[k - 1][:2], p[:2])
            t = acc / total if total > 0 else 0.5
            out.append([p[0], p[1], z0 + t * (z1 - z0)])
        lanes[lid].set("shape", format_shape(out))


def relevel_lanes(root: ET.Element, centrelines: dict[str, list[list[float]]]) -> None:
    """Give every lane the heights of its edge's centreline, internal lanes in between.

    netconvert shifts z along lanes when it offsets and cuts them at junctions;
    here each normal-lane point takes the z of the nearest centreline point, and
    each chain of internal lanes is interpolated from the incoming lane's end
    height to the outgoing lane's start height.
    """
    lanes = {lane.get("id"): lane for lane in root.iter("lane")}
    for edge in root.iter("edge"):
        line = centrelines.get(edge.get("id"))
        if edge.get("function") is not None or line is None:
            continue
        for lane in edge.iter("lane"):
            pts = parse_shape(lane.get("shape"))
            lane.set("shape", format_shape([[x, y, z_on_polyline(x, y, line)] for x, y, _ in pts]))
    for src, chain, dst in internal_chains(root):
        if src in lanes and dst in lanes and all(c in lanes for c in chain):
            z0 = parse_shape(lanes[src].get("shape"))[-1][2]
            z1 = parse_shape(lanes[dst].get("shape"))[0][2]
            relevel_chain(lanes, z0, z1, chain)
