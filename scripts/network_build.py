#!/usr/bin/env python3
"""Build a SUMO network with elevation from an OSM extract and DEM files (`h2hev network build`).

Module use (what the Rust side calls through pyo3):

    import network_build
    out = network_build.build_network("town.osm.gz", ["N50E011.hgt.zip"], "nets/town")

CLI:

    .venv/bin/python scripts/network_build.py --osm FILE.osm[.gz] --dem TILE [TILE ...] --out DIR
        [--name NAME] [--smooth-sigma-m 40] [--max-grade-pct 14] [--type-map default|urban]
        [--force]

writes DIR/<name>.net.xml.gz, DIR/grades.md (the car-lane grade distribution
before and after the repair) and DIR/PROVENANCE.md (inputs with their SHA-256,
settings). The pipeline is the one of the committed networks
(scripts/build_networks.py, `OsmDem`): netconvert with the DEM, tunnels and
bridges interpolated between their portals, Gaussian smoothing along the
roads, the grade limit, lane heights from the edge centrelines. DEM inputs:
scripts/dem.py. Before netconvert runs, the DEM files must cover the bounding
box of the extract's roads; otherwise the error names the missing tiles.
"""

from __future__ import annotations

import argparse
import gzip
import hashlib
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from build_networks import TYPE_MAPS, OsmDem, build, netconvert_exe, write_net  # noqa: E402
from dem import check_coverage, open_dem  # noqa: E402
from net_grades import format_stats, grade_stats, height_range  # noqa: E402

DEFAULT_SMOOTH_SIGMA_M = 40.0
DEFAULT_MAX_GRADE_PCT = 14.0
# Admissible settings: sigma in (0, MAX_SIGMA_M] m, grade limit in (0, MAX_GRADE_PCT] %.
MAX_SIGMA_M = 500.0
MAX_GRADE_PCT = 50.0
OSM_SUFFIXES = (".osm", ".osm.gz", ".osm.xml", ".osm.xml.gz")
# highway values of ways that no car drives on: their nodes do not widen the
# bounding box the DEM files must cover.
NON_CAR_HIGHWAYS = {"footway", "path", "cycleway", "steps", "pedestrian", "bridleway",
                    "track", "corridor", "proposed", "construction", "platform", "elevator",
                    "bus_stop", "raceway", "abandoned"}
NAME_PATTERN = re.compile(r"[A-Za-z0-9_.-]+")
GRADES_FILE = "grades.md"
PROVENANCE_FILE = "PROVENANCE.md"


def open_xml(path: Path):
    """A binary file object of an XML file, gunzipped for *.gz."""
    return gzip.open(path, "rb") if path.name.endswith(".gz") else open(path, "rb")


def iter_osm(path: Path):
    """iterparse 'end' events of an OSM XML file; ValueError names the file, line and column."""
    try:
        with open_xml(path) as fh:
            root = None
            for event, elem in ET.iterparse(fh, events=("start", "end")):
                if root is None:
                    root = elem.tag
                    if root != "osm":
                        raise ValueError(f"OSM file {path}: root element <{root}>, expected <osm> "
                                         f"(OSM XML)")
                if event == "end":
                    yield elem
    except ET.ParseError as exc:
        raise ValueError(f"OSM file {path}: {exc} (not well-formed XML)") from None
    except (gzip.BadGzipFile, EOFError) as exc:
        raise ValueError(f"OSM file {path}: not a readable gzip file ({exc})") from None


def osm_extent(path: Path) -> tuple[float, float, float, float]:
    """(west, south, east, north) of the nodes of the extract's car roads.

    Car roads are ways with a `highway` tag other than NON_CAR_HIGHWAYS. Two
    passes over the file: the roads' node ids, then their coordinates.
    """
    refs: set[str] = set()
    for elem in iter_osm(path):
        if elem.tag == "way":
            tags = {t.get("k"): t.get("v") for t in elem.iter("tag")}
            if tags.get("highway") and tags["highway"] not in NON_CAR_HIGHWAYS:
                refs.update(nd.get("ref") for nd in elem.iter("nd"))
            elem.clear()
    if not refs:
        raise ValueError(f"OSM file {path} has no roads (ways with a highway tag for cars)")
    lons, lats = [], []
    for elem in iter_osm(path):
        if elem.tag == "node":
            if elem.get("id") in refs:
                lons.append(float(elem.get("lon")))
                lats.append(float(elem.get("lat")))
            elem.clear()
    if not lons:
        raise ValueError(f"OSM file {path}: the nodes of its roads are missing")
    return min(lons), min(lats), max(lons), max(lats)


def sha256(path: Path) -> str:
    """SHA-256 (hex) of a file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def netconvert_version() -> str:
    """The version netconvert reports (`Eclipse SUMO netconvert 1.28.0` -> `1.28.0`)."""
    out = subprocess.run([netconvert_exe(), "--version"], capture_output=True, text=True).stdout
    return out.split("\n", 1)[0].rsplit(" ", 1)[-1]


def check_inputs(osm: Path, out_dir: Path, name: str, smooth_sigma_m: float,
                 max_grade_pct: float, type_map: str) -> None:
    """ValueError for a missing OSM file, a bad name or settings out of range."""
    if not osm.is_file():
        raise ValueError(f"OSM file {osm} not found")
    if not osm.name.lower().endswith(OSM_SUFFIXES):
        raise ValueError(f"OSM file {osm}: expected OSM XML ({', '.join(OSM_SUFFIXES)}); convert "
                         f"other formats first (e.g. `osmium cat {osm.name} -o extract.osm.gz`)")
    if not NAME_PATTERN.fullmatch(name):
        raise ValueError(f"network name {name!r} (from --out {out_dir} unless --name is given): "
                         f"use letters, digits, '_', '.' and '-' only")
    if not 0 < smooth_sigma_m <= MAX_SIGMA_M:
        raise ValueError(f"smooth_sigma_m {smooth_sigma_m!r}: must be in (0, {MAX_SIGMA_M:g}] m")
    if not 0 < max_grade_pct <= MAX_GRADE_PCT:
        raise ValueError(f"max_grade_pct {max_grade_pct!r}: must be in (0, {MAX_GRADE_PCT:g}] %")
    if type_map not in TYPE_MAPS:
        raise ValueError(f"type_map {type_map!r}: expected one of {sorted(TYPE_MAPS)}")


def output_paths(out_dir: Path, name: str, force: bool) -> dict[str, Path]:
    """The three output files; ValueError when some exist and `force` is not set."""
    paths = {"net": out_dir / f"{name}.net.xml.gz", "grades": out_dir / GRADES_FILE,
             "provenance": out_dir / PROVENANCE_FILE}
    present = [str(p) for p in paths.values() if p.exists()]
    if present and not force:
        raise ValueError(f"{', '.join(present)} already exist(s); choose another --out or "
                         f"replace them with --force")
    return paths


def grades_text(name: str, stats: dict[str, dict[str, float]]) -> str:
    """DIR/grades.md: the length-weighted |grade| of the car lanes before and after the repair."""
    return (f"# Grades of {name}.net.xml.gz\n\n"
            "Length-weighted |grade| of the car lanes (scripts/net_grades.py); \"before\" is "
            "netconvert's DEM heights, \"after\" the repaired network.\n\n"
            "| network | z | car-lane km | p50 % | p95 % | p99 % | max % |\n"
            "|---|---|---|---|---|---|---|\n" + format_stats(name, stats) + "\n")


def provenance_text(name: str, osm: Path, dems, settings: dict, extent, net: Path,
                    version: str) -> str:
    """DIR/PROVENANCE.md: inputs and output with SHA-256, settings, the extract's extent."""
    rows = [f"| {osm.name} | OSM extract | {osm.stat().st_size} | {sha256(osm)} |"]
    for d in dems:
        role = f"DEM, SRTM3 tile {d.tile}" if d.kind == "hgt" else "DEM, GeoTIFF (WGS 84)"
        rows.append(f"| {d.path.name} | {role} | {d.path.stat().st_size} | {sha256(d.path)} |")
    w, s, e, n = extent
    return "\n".join([
        f"# Provenance of {name}.net.xml.gz", "",
        f"Built by `h2hev network build` (scripts/network_build.py) with SUMO netconvert "
        f"{version}; the pipeline is described in sumo-networks/README.md.", "",
        "| input | role | bytes | sha256 |", "|---|---|---|---|", *rows, "",
        f"- roads of the extract: longitude {w:.5f} to {e:.5f}, latitude {s:.5f} to {n:.5f}",
        f"- type map: {settings['type_map']} ({', '.join(TYPE_MAPS[settings['type_map']])} of "
        f"SUMO {version})",
        "- heights: DEM sampled by netconvert"
        f"{' (SRTM tiles void-filled first)' if any(d.kind == 'hgt' for d in dems) else ''}, "
        "tunnels and bridges interpolated between their portals, Gaussian smoothing along the "
        "roads "
        f"(sigma {settings['smooth_sigma_m']:g} m), grade limit {settings['max_grade_pct']:g} %",
        f"- output: {net.name}, sha256 {sha256(net)}", "",
        "Map data (c) OpenStreetMap contributors (check the extract's licence, ODbL 1.0 "
        "for current OSM data); SRTM is NASA/USGS data in the public domain.", ""])


def build_network(osm, dems, out_dir, name=None, smooth_sigma_m=DEFAULT_SMOOTH_SIGMA_M,
                  max_grade_pct=DEFAULT_MAX_GRADE_PCT, type_map="default", force=False) -> dict:
    """Build DIR/<name>.net.xml.gz with the grade report and the provenance note.

    `name` defaults to the name of `out_dir`. Raises ValueError for missing or
    unreadable inputs, settings out of range, DEM files that do not cover the
    roads (naming the missing tiles) and outputs that exist without `force`.
    Returns {"network", "net_file", "grades_file", "provenance_file", "dems",
    "extent", "heights_m", "grades": {"before": ..., "after": ...}}.
    """
    osm, out_dir = Path(osm), Path(out_dir)
    name = name or out_dir.resolve().name
    check_inputs(osm, out_dir, name, smooth_sigma_m, max_grade_pct, type_map)
    if not dems:
        raise ValueError("no DEM file given; pass the SRTM tiles of the extract (--dem)")
    opened = [open_dem(p) for p in dems]
    paths = output_paths(out_dir, name, force)
    extent = osm_extent(osm)
    check_coverage(extent, opened, f"OSM file {osm}")
    source = OsmDem(osm.resolve(), [d.path.resolve() for d in opened], type_map, smooth_sigma_m,
                    max_grade_pct / 100.0)  # absolute: netconvert runs in the build folder
    version = netconvert_version()
    note = (f"OSM extract {osm.name} with heights from {', '.join(d.path.name for d in opened)}, "
            f"tunnels/bridges interpolated, smoothed (sigma {smooth_sigma_m:g} m), grade limit "
            f"{max_grade_pct:g} %. Built by h2hev network build (scripts/network_build.py, SUMO "
            f"netconvert {version}); see sumo-networks/README.md")
    with tempfile.TemporaryDirectory(prefix=f"network-build-{name}-") as tmp:
        before, after = build(source.recipe(name, note), Path(tmp))
        stats = {"before": grade_stats(before), "after": grade_stats(after)}
        out_dir.mkdir(parents=True, exist_ok=True)
        write_net(ET.parse(after).getroot(), paths["net"], note)
    settings = {"type_map": type_map, "smooth_sigma_m": smooth_sigma_m,
                "max_grade_pct": max_grade_pct}
    paths["grades"].write_text(grades_text(name, stats), encoding="utf-8")
    paths["provenance"].write_text(
        provenance_text(name, osm, opened, settings, extent, paths["net"], version),
        encoding="utf-8")
    return {"network": name, "net_file": str(paths["net"]), "grades_file": str(paths["grades"]),
            "provenance_file": str(paths["provenance"]), "dems": [d.path.name for d in opened],
            "extent": list(extent), "heights_m": list(height_range(paths["net"])), "grades": stats}


def main(argv: list[str] | None = None) -> int:
    """CLI: build one network; print the grade table."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--osm", required=True, type=Path, help="OSM XML extract (.osm, .osm.gz)")
    ap.add_argument("--dem", required=True, nargs="+", action="extend", type=Path,
                    help="SRTM3 tiles (.hgt, .hgt.zip) or WGS 84 GeoTIFFs covering the extract")
    ap.add_argument("--out", required=True, type=Path, help="output folder")
    ap.add_argument("--name", default=None, help="network name (default: the --out folder's name)")
    ap.add_argument("--smooth-sigma-m", type=float, default=DEFAULT_SMOOTH_SIGMA_M)
    ap.add_argument("--max-grade-pct", type=float, default=DEFAULT_MAX_GRADE_PCT)
    ap.add_argument("--type-map", choices=sorted(TYPE_MAPS), default="default")
    ap.add_argument("--force", action="store_true", help="replace the outputs in --out")
    args = ap.parse_args(argv)
    try:
        out = build_network(args.osm, args.dem, args.out, args.name, args.smooth_sigma_m,
                            args.max_grade_pct, args.type_map, args.force)
    except ValueError as exc:
        print(f"network_build: error: {exc}", file=sys.stderr)
        return 2
    print(Path(out["grades_file"]).read_text(encoding="utf-8"), end="")
    print(f"wrote {out['net_file']}, {out['grades_file']}, {out['provenance_file']}",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
