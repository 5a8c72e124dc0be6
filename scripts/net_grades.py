"""Length-weighted grade distribution of the car lanes of a SUMO network.

Used by scripts/build_networks.py (--report, and the table printed after a
build) and by the tests. Only non-internal lanes that admit vclass passenger
count; each shape segment weighs by its horizontal length.
"""

from __future__ import annotations

import gzip
import math
import xml.etree.ElementTree as ET
from pathlib import Path


def lane_allows_passenger(lane: ET.Element) -> bool:
    """True when a net lane admits vclass passenger."""
    allow, disallow = lane.get("allow"), lane.get("disallow")
    if allow is not None:
        return allow == "all" or "passenger" in allow.split()
    return disallow is None or "passenger" not in disallow.split()


def car_lane_shapes(net_path: Path):
    """Yield the shape string of every non-internal lane that admits passenger cars."""
    opener = gzip.open if str(net_path).endswith(".gz") else open
    with opener(net_path, "rb") as fh:
        for _, elem in ET.iterparse(fh, events=("end",)):
            if elem.tag != "edge":
                continue
            if elem.get("function") is None:
                for lane in elem.iter("lane"):
                    if lane_allows_passenger(lane):
                        yield lane.get("shape")
            elem.clear()


def lane_segments(net_path: Path):
    """Yield (horizontal length m, |grade| %) of every car-lane shape segment."""
    for shape in car_lane_shapes(net_path):
        yield from shape_segments(shape)


def height_range(net_path: Path) -> tuple[float, float]:
    """Lowest and highest z (m) of the car-lane shape points (0 for 2-D shapes)."""
    zs = [float(c[2]) if len(c) > 2 else 0.0 for shape in car_lane_shapes(net_path)
          for c in (tok.split(",") for tok in shape.split())]
    return min(zs), max(zs)


def shape_segments(shape: str):
    """Yield (horizontal length, |grade| %) of the segments of a SUMO shape string."""
    pts = [[float(c) for c in tok.split(",")] for tok in shape.split()]
    for a, b in zip(pts, pts[1:]):
        dl = math.hypot(b[0] - a[0], b[1] - a[1])
        if dl > 1e-6:
            za = a[2] if len(a) > 2 else 0.0
            zb = b[2] if len(b) > 2 else 0.0
            yield dl, abs(zb - za) / dl * 100.0


def weighted_percentile(pairs: list[tuple[float, float]], q: float) -> float:
    """Length-weighted percentile q (0-100) of (weight, value) pairs."""
    pairs = sorted(pairs, key=lambda p: p[1])
    total = sum(w for w, _ in pairs)
    acc = 0.0
    for w, v in pairs:
        acc += w
        if acc >= q / 100.0 * total:
            return v
    return pairs[-1][1]


def grade_stats(net_path: Path) -> dict[str, float]:
    """Length-weighted |grade| (%) distribution of car lanes: p50, p95, p99, max."""
    segs = list(lane_segments(net_path))
    return {"lane_km": sum(w for w, _ in segs) / 1000.0,
            "p50": weighted_percentile(segs, 50), "p95": weighted_percentile(segs, 95),
            "p99": weighted_percentile(segs, 99), "max": max(g for _, g in segs)}


def format_stats(name: str, stats: dict[str, dict[str, float]]) -> str:
    """Markdown rows for a network's grade stats before/after."""
    rows = []
    for when in ("before", "after"):
        s = stats[when]
        rows.append(f"| {name} | {when} | {s['lane_km']:.1f} | {s['p50']:.1f} | "
                    f"{s['p95']:.1f} | {s['p99']:.1f} | {s['max']:.1f} |")
    return "\n".join(rows)
