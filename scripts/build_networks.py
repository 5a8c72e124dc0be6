#!/usr/bin/env python3
"""Build the SUMO networks with elevation in sumo-networks/ from their sources.

Usage (after `bash scripts/setup.sh`):

    .venv/bin/python scripts/build_networks.py            # rebuild all networks
    .venv/bin/python scripts/build_networks.py monaco     # rebuild one
    .venv/bin/python scripts/build_networks.py --report   # grade table, before/after repair

Every network is built in three steps:
  1. netconvert reads the source (OSM + GeoTIFF, or a SUMO net) and writes
     plain XML (nodes, edges, connections, traffic lights, types);
  2. Python sets z on every node and every edge shape point (Monaco, Andorra:
     DEM artefact repair; Berlin: flat reference, every height 0 m);
  3. netconvert rebuilds the network from the edited plain XML.
The output is made byte-reproducible by replacing netconvert's header comment
(date, absolute paths) with a fixed one and gzipping with a zero timestamp.
"""

from __future__ import annotations

import argparse
import gzip
import heapq
import math
import os
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

sys.path.insert(0, str(Path(__file__).resolve().parent))
from lane_heights import relevel_lanes  # noqa: E402
from net_grades import format_stats, grade_stats  # noqa: E402
from srtm import void_filled_geotiff  # noqa: E402

REPO_ROOT = Path(__file__).resolve().parent.parent
NETWORKS_DIR = REPO_ROOT / "sumo-networks"

# Along-network Gaussian smoothing of the DEM heights (metres). Andorra's roads run
# across 30-40 degree slopes, where the 90 m DEM cells differ by tens of metres.
MONACO_SMOOTH_SIGMA_M = 40.0
ANDORRA_SMOOTH_SIGMA_M = 80.0
BAYREUTH_SMOOTH_SIGMA_M = 40.0
# Grade limit applied after smoothing (fraction); DEM cliffs exceed real road grades.
MONACO_MAX_GRADE = 0.14
ANDORRA_MAX_GRADE = 0.14
BAYREUTH_MAX_GRADE = 0.14
# Maximum spacing of edge shape points after densification (metres).
MAX_POINT_SPACING_M = 20.0
# Edge params (imported from OSM tags) that mark a structure whose DEM height is wrong.
STRUCTURE_KEYS = ("tunnel", "bridge")


# --------------------------------------------------------------------------- tools

def sumo_home() -> Path:
    """Return SUMO_HOME of the installed eclipse-sumo package (or the environment)."""
    env = os.environ.get("SUMO_HOME")
    if env:
        return Path(env)
    try:
        import sumo  # the eclipse-sumo wheel
    except ImportError as exc:
        raise SystemExit("eclipse-sumo is not installed: run `bash scripts/setup.sh` "
                         "and use .venv/bin/python") from exc
    return Path(sumo.SUMO_HOME)


def netconvert_exe() -> str:
    """Return the netconvert executable of the installed SUMO."""
    for cand in (sumo_home() / "bin" / "netconvert", Path(sys.executable).parent / "netconvert"):
        if cand.exists():
            return str(cand)
    found = shutil.which("netconvert")
    if not found:
        raise SystemExit("netconvert not found: run `bash scripts/setup.sh`")
    return found


def run_netconvert(args: list[str], cwd: Path) -> None:
    """Run netconvert with `args` in `cwd`; raise with its log on failure."""
    env = dict(os.environ)
    proj = str(sumo_home() / "data" / "proj")
    env.setdefault("PROJ_LIB", proj)
    env.setdefault("PROJ_DATA", proj)
    cmd = [netconvert_exe(), "--no-warnings", *args]
    res = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    if res.returncode != 0:
        raise RuntimeError(f"netconvert failed ({res.returncode}): {' '.join(cmd)}\n"
                           f"{res.stdout}\n{res.stderr}")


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


# --------------------------------------------------------------------------- output

def centrelines_of(net: PlainNet) -> dict[str, list[list[float]]]:
    """Edge id -> 3-D centreline of the plain edges."""
    return {e.get("id"): edge_points(net, e) for e in net.edges}


def write_net(root: ET.Element, out_path: Path, note: str) -> None:
    """Write a net with a fixed header comment; gzip (timestamp 0) for *.gz paths."""
    body = ET.tostring(root, encoding="unicode")
    text = f'<?xml version="1.0" encoding="UTF-8"?>\n\n<!-- {note} -->\n\n{body}\n'
    out_path.parent.mkdir(parents=True, exist_ok=True)
    if str(out_path).endswith(".gz"):
        with open(out_path, "wb") as raw:
            with gzip.GzipFile(filename="", mode="wb", fileobj=raw, mtime=0, compresslevel=9) as gz:
                gz.write(text.encode("utf-8"))
    else:
        out_path.write_text(text, encoding="utf-8")


# --------------------------------------------------------------------------- recipes

@dataclass
class Recipe:
    """How one network is built: stage-1 netconvert args and the z edit.

    `stage1_args(work)` may first derive files into the build folder `work`
    (Andorra's void-filled GeoTIFF) and returns the netconvert arguments.
    """
    name: str
    stage1_args: Callable[[Path], list[str]]
    edit_z: Callable[[PlainNet], None]
    description: str


def typemaps() -> str:
    """OSM type maps: SUMO's defaults with urban speed limits."""
    t = sumo_home() / "data" / "typemap"
    return f"{t / 'osmNetconvert.typ.xml'},{t / 'osmNetconvertUrbanDe.typ.xml'}"


DEM_OSM_ARGS = ["--osm.all-attributes", "--osm.extra-attributes", "tunnel,bridge,layer",
                "--ramps.guess", "--junctions.join", "--roundabouts.guess",
                "--tls.guess-signals", "--tls.discard-simple", "--tls.join"]


COMMON_CAR_ARGS = ["--keep-edges.by-vclass", "passenger", "--remove-edges.isolated",
                   "--keep-edges.components", "1"]


def recipes() -> dict[str, Recipe]:
    """The networks this script builds, by name."""
    mon = NETWORKS_DIR / "monaco" / "source"
    ber = NETWORKS_DIR / "berlin" / "source"
    return {
        "monaco": Recipe(
            "monaco",
            lambda work: ["--osm-files", str(mon / "monaco.osm"),
                          "--heightmap.geotiff", str(mon / "N43E007_srtm3v21_voidfilled.tif"),
                          "--type-files", typemaps(), *COMMON_CAR_ARGS, *DEM_OSM_ARGS],
            lambda net: repair_dem(net, MONACO_SMOOTH_SIGMA_M, MONACO_MAX_GRADE),
            "OSM Monaco with SRTM3 heights, tunnels/bridges interpolated, smoothed"),
        "berlin": Recipe(
            "berlin",
            lambda work: ["--sumo-net-file", str(ber / "osm.net.xml.gz"), *COMMON_CAR_ARGS],
            lambda net: apply_terrain(net, flat),
            "OSM south-east Berlin from SUMO's examples, flat reference (every height 0 m)"),
        "andorra": Recipe(
            "andorra", andorra_stage1_args,
            lambda net: repair_dem(net, ANDORRA_SMOOTH_SIGMA_M, ANDORRA_MAX_GRADE),
            "OSM Andorra (2013) with void-filled SRTM3 heights, tunnels/bridges "
            "interpolated, smoothed"),
        "bayreuth": Recipe(
            "bayreuth", bayreuth_stage1_args,
            lambda net: repair_dem(net, BAYREUTH_SMOOTH_SIGMA_M, BAYREUTH_MAX_GRADE),
            "OSM north Bayreuth (2014) with void-filled SRTM3 heights (two tiles), "
            "tunnels/bridges interpolated, smoothed"),
    }


def andorra_stage1_args(work: Path) -> list[str]:
    """Fill the SRTM tile's voids into `work`; return Andorra's netconvert arguments.

    SUMO's default type map only (no urban limits: most of the network is
    mountain road); OSM maxspeed tags override it.
    """
    src = NETWORKS_DIR / "andorra" / "source"
    tif = work / "N42E001_voidfilled.tif"
    void_filled_geotiff(src / "N42E001.hgt.zip", tif)
    osm_types = sumo_home() / "data" / "typemap" / "osmNetconvert.typ.xml"
    return ["--osm-files", str(src / "andorra.osm.gz"), "--heightmap.geotiff", str(tif),
            "--type-files", str(osm_types), *COMMON_CAR_ARGS, *DEM_OSM_ARGS]


def bayreuth_stage1_args(work: Path) -> list[str]:
    """Fill the voids of both SRTM tiles into `work`; return Bayreuth's netconvert arguments.

    The extract straddles 50 N, so netconvert samples two GeoTIFFs (each point
    from the tile that contains it). SUMO's default type map only, as for
    Andorra: the extract holds the A9 motorway and country roads besides the
    town; OSM maxspeed tags override it.
    """
    src = NETWORKS_DIR / "bayreuth" / "source"
    tifs = []
    for tile in ("N49E011", "N50E011"):
        tif = work / f"{tile}_voidfilled.tif"
        void_filled_geotiff(src / f"{tile}.hgt.zip", tif)
        tifs.append(str(tif))
    osm_types = sumo_home() / "data" / "typemap" / "osmNetconvert.typ.xml"
    return ["--osm-files", str(src / "north-bayreuth.osm.gz"),
            "--heightmap.geotiff", ",".join(tifs),
            "--type-files", str(osm_types), *COMMON_CAR_ARGS, *DEM_OSM_ARGS]


def stage1(recipe: Recipe, work: Path) -> Path:
    """Run netconvert on the sources; return the plain-XML prefix."""
    prefix = work / "plain"
    run_netconvert([*recipe.stage1_args(work), "--plain-output-prefix", str(prefix),
                    "-o", str(work / "stage1.net.xml")], work)
    return prefix


def stage3(prefix: Path, out_xml: Path) -> None:
    """Rebuild a network from plain XML files at `prefix`."""
    p = str(prefix)
    run_netconvert(["--node-files", f"{p}.nod.xml", "--edge-files", f"{p}.edg.xml",
                    "--connection-files", f"{p}.con.xml", "--tllogic-files", f"{p}.tll.xml",
                    "--type-files", f"{p}.typ.xml", "--offset.disable-normalization",
                    "-o", str(out_xml)], out_xml.parent)


def build(recipe: Recipe, work: Path) -> tuple[Path, Path]:
    """Build `recipe` in `work`; return (net before z edit, net after z edit)."""
    prefix = stage1(recipe, work)
    before = work / "before.net.xml"
    stage3(prefix, before)
    net = read_plain(prefix)
    recipe.edit_z(net)
    edited = work / "edited"
    for ext in ("con", "tll", "typ"):
        shutil.copyfile(f"{prefix}.{ext}.xml", f"{edited}.{ext}.xml")
    write_plain(net, edited)
    raw_after = work / "after-raw.net.xml"
    stage3(edited, raw_after)
    root = ET.parse(raw_after).getroot()
    relevel_lanes(root, centrelines_of(net))
    after = work / "after.net.xml"
    write_net(root, after, recipe.description)
    return before, after


def output_path(name: str) -> Path:
    """Path of the built network `name`."""
    return NETWORKS_DIR / name / f"{name}.net.xml.gz"


def build_and_install(recipe: Recipe) -> dict[str, dict[str, float]]:
    """Build a network into sumo-networks/<name>/; return grade stats before/after."""
    with tempfile.TemporaryDirectory(prefix=f"build-{recipe.name}-") as tmp:
        before, after = build(recipe, Path(tmp))
        note = (f"{recipe.description}. Built by scripts/build_networks.py {recipe.name} "
                f"(SUMO netconvert 1.28.0); see sumo-networks/README.md")
        write_net(ET.parse(after).getroot(), output_path(recipe.name), note)
        return {"before": grade_stats(before), "after": grade_stats(after)}


def report(names: list[str]) -> str:
    """Rebuild in a temp folder (installing nothing) and return the grade table."""
    lines = ["| network | z | car-lane km | p50 % | p95 % | p99 % | max % |",
             "|---|---|---|---|---|---|---|"]
    for name in names:
        with tempfile.TemporaryDirectory(prefix=f"report-{name}-") as tmp:
            before, after = build(recipes()[name], Path(tmp))
            lines.append(format_stats(name, {"before": grade_stats(before),
                                             "after": grade_stats(after)}))
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """CLI entry point."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("networks", nargs="*", help=f"networks to build (default: all of {list(recipes())})")
    ap.add_argument("--report", action="store_true",
                    help="print the car-lane grade distribution before/after the z edit; write nothing")
    args = ap.parse_args(argv)
    names = args.networks or list(recipes())
    unknown = [n for n in names if n not in recipes()]
    if unknown:
        ap.error(f"unknown network(s) {unknown}; known: {list(recipes())}")
    if args.report:
        print(report(names))
        return 0
    lines = ["| network | z | car-lane km | p50 % | p95 % | p99 % | max % |",
             "|---|---|---|---|---|---|---|"]
    for name in names:
        lines.append(format_stats(name, build_and_install(recipes()[name])))
        print(f"built {output_path(name).relative_to(REPO_ROOT)}", file=sys.stderr)
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
