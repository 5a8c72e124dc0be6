"""Heights of plain-XML SUMO networks: the DEM repair and the flat reference.

scripts/build_networks.py (the committed networks) and scripts/network_build.py
(`h2hev network build`) read netconvert's plain XML into a PlainNet, set z on
every node and every (densified) edge shape point here, and rebuild the
network from it. The repair (sumo-networks/README.md, "repair of the DEM
heights"): tunnels and bridges interpolated between their portals, Gaussian
smoothing along the roads, and a grade limit by grade-limited envelopes.
"""

from __future__ import annotations

import heapq
import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

# Maximum spacing of edge shape points after densification (metres).
MAX_POINT_SPACING_M = 20.0
# Edge params (imported from OSM tags) that mark a structure whose DEM height is wrong.
STRUCTURE_KEYS = ("tunnel", "bridge")


# --------------------------------------------------------------------------- plain XML model

@dataclass
class PlainNet:
    """Plain-XML nodes and edges with their 3-D geometry, editable in place."""
    node_tree: ET.ElementTree
    edge_tree: ET.ElementTree
    nodes: dict[str, ET.Element] = field(default_factory=dict)
    edges: list[ET.Element] = field(default_factory=list)


def read_plain(prefix: Path) -> PlainNet:
    """Read `<prefix>.nod.xml` and `<prefix>.edg.xml`."""
    node_tree = ET.parse(f"{prefix}.nod.xml")
    edge_tree = ET.parse(f"{prefix}.edg.xml")
    net = PlainNet(node_tree, edge_tree)
    net.nodes = {n.get("id"): n for n in node_tree.getroot().iter("node")}
    net.edges = list(edge_tree.getroot().iter("edge"))
    return net


def write_plain(net: PlainNet, prefix: Path) -> None:
    """Write the (edited) nodes and edges to `<prefix>.nod.xml` / `<prefix>.edg.xml`."""
    net.node_tree.write(f"{prefix}.nod.xml", encoding="UTF-8", xml_declaration=True)
    net.edge_tree.write(f"{prefix}.edg.xml", encoding="UTF-8", xml_declaration=True)


def node_xyz(node: ET.Element) -> list[float]:
    """Return [x, y, z] of a plain node (z = 0 when absent)."""
    return [float(node.get("x")), float(node.get("y")), float(node.get("z", "0"))]


def edge_points(net: PlainNet, edge: ET.Element) -> list[list[float]]:
    """Return the edge's shape as [[x, y, z], ...], from its nodes when it has no shape."""
    shape = edge.get("shape")
    if not shape:
        return [node_xyz(net.nodes[edge.get("from")]), node_xyz(net.nodes[edge.get("to")])]
    pts = []
    for tok in shape.split():
        c = [float(v) for v in tok.split(",")]
        pts.append(c if len(c) == 3 else [c[0], c[1], 0.0])
    return pts


def set_node_z(node: ET.Element, z: float) -> None:
    """Set a plain node's z attribute (2 decimals, as netconvert writes)."""
    node.set("z", f"{z:.2f}")


def set_edge_points(edge: ET.Element, pts: list[list[float]]) -> None:
    """Write [[x, y, z], ...] back as the edge's shape attribute."""
    edge.set("shape", " ".join(f"{x:.2f},{y:.2f},{z:.2f}" for x, y, z in pts))


def densify(pts: list[list[float]], max_spacing: float) -> list[list[float]]:
    """Insert points so that no horizontal segment is longer than `max_spacing`."""
    out = [pts[0]]
    for a, b in zip(pts, pts[1:]):
        n = max(1, math.ceil(math.hypot(b[0] - a[0], b[1] - a[1]) / max_spacing))
        for k in range(1, n + 1):
            t = k / n
            out.append([a[i] + t * (b[i] - a[i]) for i in range(3)])
    return out


# --------------------------------------------------------------------------- point graph

@dataclass
class PointGraph:
    """Every node and edge shape point as a vertex, linked along the roads.

    Vertex keys: ("n", node_id) for nodes, ("e", edge_index, point_index) for
    shape points. Shape end points are linked to their node (they need not
    coincide with it, e.g. after junction joining).
    """
    z: dict[tuple, float] = field(default_factory=dict)
    adj: dict[tuple, list[tuple[tuple, float]]] = field(default_factory=dict)

    def add_link(self, a: tuple, b: tuple, dist: float) -> None:
        """Link vertices a and b with horizontal distance `dist` (>= 1 cm)."""
        d = max(dist, 0.01)
        self.adj.setdefault(a, []).append((b, d))
        self.adj.setdefault(b, []).append((a, d))


def build_point_graph(net: PlainNet, edge_pts: list[list[list[float]]]) -> PointGraph:
    """Build the point graph of all nodes and the given per-edge point lists."""
    g = PointGraph()
    for nid, node in net.nodes.items():
        g.z[("n", nid)] = node_xyz(node)[2]
        g.adj.setdefault(("n", nid), [])
    for ei, (edge, pts) in enumerate(zip(net.edges, edge_pts)):
        keys = [("e", ei, k) for k in range(len(pts))]
        for key, p in zip(keys, pts):
            g.z[key] = p[2]
        for k in range(len(pts) - 1):
            g.add_link(keys[k], keys[k + 1], math.dist(pts[k][:2], pts[k + 1][:2]))
        for key, p, nid in ((keys[0], pts[0], edge.get("from")), (keys[-1], pts[-1], edge.get("to"))):
            g.add_link(key, ("n", nid), math.dist(p[:2], node_xyz(net.nodes[nid])[:2]))
    return g


def dijkstra(g: PointGraph, sources: list[tuple], allowed: set | None = None,
             radius: float = math.inf) -> dict[tuple, float]:
    """Network distance from the nearest of `sources` (optionally within `allowed`)."""
    dist = {s: 0.0 for s in sources}
    heap = [(0.0, i, s) for i, s in enumerate(sources)]
    counter = len(heap)
    while heap:
        d, _, v = heapq.heappop(heap)
        if d > dist.get(v, math.inf):
            continue
        for w, step in g.adj[v]:
            nd = d + step
            if nd <= radius and nd < dist.get(w, math.inf) and (allowed is None or w in allowed):
                dist[w] = nd
                counter += 1
                heapq.heappush(heap, (nd, counter, w))
    return dist


def apply_graph_z(net: PlainNet, edge_pts: list[list[list[float]]], g: PointGraph) -> None:
    """Copy the graph's z back into the plain nodes and edge shapes."""
    for nid, node in net.nodes.items():
        set_node_z(node, g.z[("n", nid)])
    for ei, (edge, pts) in enumerate(zip(net.edges, edge_pts)):
        set_edge_points(edge, [[p[0], p[1], g.z[("e", ei, k)]] for k, p in enumerate(pts)])


# --------------------------------------------------------------------------- Monaco repair

def is_structure(edge: ET.Element) -> bool:
    """True for edges tagged as tunnel or bridge in OSM (imported as edge params)."""
    for p in edge.findall("param"):
        if p.get("key") in STRUCTURE_KEYS and p.get("value", "no") != "no":
            return True
    return False


def structure_components(g: PointGraph, net: PlainNet, edge_pts) -> list[tuple[set, list]]:
    """Group structure vertices into connected components; return (vertices, portals).

    A portal is a node of a structure edge that also touches a non-structure
    edge: there the road is at the terrain surface and the DEM height holds.
    """
    struct_vertices: set = set()
    node_kinds: dict[str, set] = {}
    for ei, (edge, pts) in enumerate(zip(net.edges, edge_pts)):
        s = is_structure(edge)
        for nid in (edge.get("from"), edge.get("to")):
            node_kinds.setdefault(nid, set()).add(s)
        if s:
            struct_vertices.update(("e", ei, k) for k in range(len(pts)))
            struct_vertices.update({("n", edge.get("from")), ("n", edge.get("to"))})
    seen: set = set()
    comps = []
    for start in sorted(struct_vertices, key=repr):
        if start in seen:
            continue
        comp = set(dijkstra(g, [start], allowed=struct_vertices))
        seen |= comp
        portals = sorted((v for v in comp if v[0] == "n" and node_kinds[v[1]] == {True, False}),
                         key=repr)
        comps.append((comp, portals))
    return comps


def interpolate_structures(g: PointGraph, net: PlainNet, edge_pts) -> int:
    """Set tunnel/bridge heights by interpolation between portal heights.

    z(p) = sum_i z_i / d_i(p) / sum_i 1 / d_i(p), with d_i the along-road
    distance from portal i inside the structure. For a chain with two portals
    this is the linear interpolation over along-path distance. Returns the
    number of vertices changed.
    """
    changed = 0
    for comp, portals in structure_components(g, net, edge_pts):
        if not portals:
            continue
        dists = [dijkstra(g, [p], allowed=comp) for p in portals]
        zs = [g.z[p] for p in portals]
        for v in comp:
            if v in portals:
                continue
            ws = [1.0 / max(d.get(v, math.inf), 1e-3) for d in dists]
            if sum(ws) > 0:
                g.z[v] = sum(w * z for w, z in zip(ws, zs)) / sum(ws)
                changed += 1
    return changed


def vertex_weights(g: PointGraph) -> dict[tuple, float]:
    """Quadrature weight of each vertex: half the length of its incident links."""
    return {v: max(0.5 * sum(d for _, d in links), 0.01) for v, links in g.adj.items()}


def gaussian_smooth(g: PointGraph, sigma: float) -> None:
    """Smooth z along the road network with a Gaussian kernel of width `sigma`.

    z'(p) = sum_q w(d(p,q)) dS_q z(q) / sum_q w(d(p,q)) dS_q with
    w(d) = exp(-d^2 / (2 sigma^2)), d the along-network distance (up to 3 sigma)
    and dS_q the length each vertex represents.
    """
    weights = vertex_weights(g)
    new_z = {}
    for v in g.adj:
        num = den = 0.0
        for w, d in dijkstra(g, [v], radius=3.0 * sigma).items():
            k = math.exp(-0.5 * (d / sigma) ** 2) * weights[w]
            num += k * g.z[w]
            den += k
        new_z[v] = num / den
    g.z.update(new_z)


def envelope(g: PointGraph, grade: float, upper: bool) -> dict[tuple, float]:
    """Tightest grade-limited envelope of z (one Dijkstra over all vertices).

    upper: U(p) = min_q z(q) + grade * d(p, q)  (largest function <= z with
    |dz| <= grade * d); lower: L(p) = max_q z(q) - grade * d(p, q).
    """
    sign = 1.0 if upper else -1.0
    best = {v: sign * z for v, z in g.z.items()}
    heap = [(val, i, v) for i, (v, val) in enumerate(sorted(best.items(), key=lambda kv: repr(kv[0])))]
    heapq.heapify(heap)
    counter = len(heap)
    while heap:
        val, _, v = heapq.heappop(heap)
        if val > best[v]:
            continue
        for w, d in g.adj[v]:
            cand = val + grade * d
            if cand < best[w]:
                best[w] = cand
                counter += 1
                heapq.heappush(heap, (cand, counter, w))
    return {v: sign * val for v, val in best.items()}


def limit_grade(g: PointGraph, max_grade: float) -> None:
    """Limit |grade| along the roads to `max_grade` (fraction), changing z minimally.

    z' = (U + L) / 2 with U, L the upper and lower grade-limited envelopes: peaks
    are cut and pits filled by equal halves; where the grade is already within
    the limit, U = L = z and nothing moves. The mean of two functions with
    |dz| <= g d satisfies it too.
    """
    up = envelope(g, max_grade, upper=True)
    low = envelope(g, max_grade, upper=False)
    for v in g.z:
        g.z[v] = 0.5 * (up[v] + low[v])


def repair_dem(net: PlainNet, sigma_m: float, max_grade: float) -> None:
    """Repair DEM artefacts: interpolate tunnels/bridges, smooth (sigma_m), limit the grade."""
    edge_pts = [densify(edge_points(net, e), MAX_POINT_SPACING_M) for e in net.edges]
    g = build_point_graph(net, edge_pts)
    interpolate_structures(g, net, edge_pts)
    gaussian_smooth(g, sigma_m)
    limit_grade(g, max_grade)
    apply_graph_z(net, edge_pts, g)


# --------------------------------------------------------------------------- Berlin: flat

# Berlin is the flat reference network: every height is this value (m). Its
# real relief (about 30-60 m) is not modelled; the elevated city is Bayreuth.
FLAT_REFERENCE_Z_M = 0.0


def flat(x: float, y: float) -> float:
    """Height (m) of the flat reference at network position (x, y): constant."""
    return FLAT_REFERENCE_Z_M


def apply_terrain(net: PlainNet, terrain) -> None:
    """Set z = terrain(x, y) on every node and every (densified) edge shape point."""
    for node in net.nodes.values():
        x, y, _ = node_xyz(node)
        set_node_z(node, terrain(x, y))
    for edge in net.edges:
        pts = densify(edge_points(net, edge), MAX_POINT_SPACING_M)
        set_edge_points(edge, [[x, y, terrain(x, y)] for x, y, _ in pts])


def centrelines_of(net: PlainNet) -> dict[str, list[list[float]]]:
    """Edge id -> 3-D centreline of the plain edges."""
    return {e.get("id"): edge_points(net, e) for e in net.edges}
