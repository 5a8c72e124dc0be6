#!/usr/bin/env python3
"""Build the SUMO networks with elevation in sumo-networks/ from their sources.

Usage (after `bash scripts/setup.sh`):

    .venv/bin/python scripts/build_networks.py            # rebuild all networks
    .venv/bin/python scripts/build_networks.py monaco     # rebuild one
    .venv/bin/python scripts/build_networks.py --report   # grade table, before/after repair

Every network is built in three steps:
  1. netconvert reads the source (OSM + DEM files, or a SUMO net) and writes
     plain XML (nodes, edges, connections, traffic lights, types);
  2. Python sets z on every node and every edge shape point (scripts/net_elevation.py;
     Monaco, Andorra, Bayreuth: DEM artefact repair; Berlin: flat reference,
     every height 0 m);
  3. netconvert rebuilds the network from the edited plain XML.
The OSM + DEM recipes are instances of `OsmDem`, which `h2hev network build`
(scripts/network_build.py) uses for a user's extract and tiles.
The output is made byte-reproducible by replacing netconvert's header comment
(date, absolute paths) with a fixed one and gzipping with a zero timestamp.
"""

from __future__ import annotations

import argparse
import gzip
import os
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

sys.path.insert(0, str(Path(__file__).resolve().parent))
from dem import heightmaps, open_dem  # noqa: E402
from lane_heights import relevel_lanes  # noqa: E402
from net_elevation import (  # noqa: E402
    PlainNet, apply_terrain, centrelines_of, flat, read_plain, repair_dem, write_plain)
from net_grades import format_stats, grade_stats  # noqa: E402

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


# --------------------------------------------------------------------------- output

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


# netconvert type maps (in $SUMO_HOME/data/typemap) by the name `h2hev network build
# --type-map` takes: SUMO's defaults, or with urban speed limits (50 km/h on the
# main road classes without a maxspeed tag) as for Monaco.
TYPE_MAPS = {"default": ("osmNetconvert.typ.xml",),
             "urban": ("osmNetconvert.typ.xml", "osmNetconvertUrbanDe.typ.xml")}


def type_files(type_map: str) -> str:
    """The `--type-files` value of a TYPE_MAPS entry (comma-separated paths)."""
    t = sumo_home() / "data" / "typemap"
    return ",".join(str(t / f) for f in TYPE_MAPS[type_map])


DEM_OSM_ARGS = ["--osm.all-attributes", "--osm.extra-attributes", "tunnel,bridge,layer",
                "--ramps.guess", "--junctions.join", "--roundabouts.guess",
                "--tls.guess-signals", "--tls.discard-simple", "--tls.join"]


COMMON_CAR_ARGS = ["--keep-edges.by-vclass", "passenger", "--remove-edges.isolated",
                   "--keep-edges.components", "1"]


@dataclass
class OsmDem:
    """An OSM extract with its DEM files and the repair settings: a network with elevation.

    `dems`: SRTM3 `.hgt`/`.hgt.zip` tiles (void-filled into GeoTIFFs in the
    build folder) or GeoTIFFs in WGS 84 (given to netconvert as they are).
    `max_grade` is a fraction.
    """
    osm: Path
    dems: list[Path]
    type_map: str
    smooth_sigma_m: float
    max_grade: float

    def stage1_args(self, work: Path) -> list[str]:
        """Prepare the DEM files in `work`; return the netconvert arguments."""
        maps = heightmaps([open_dem(p) for p in self.dems], work)
        return ["--osm-files", str(self.osm), "--heightmap.geotiff", ",".join(maps),
                "--type-files", type_files(self.type_map), *COMMON_CAR_ARGS, *DEM_OSM_ARGS]

    def recipe(self, name: str, description: str) -> Recipe:
        """The recipe: netconvert with the DEM, then repair_dem with the settings."""
        return Recipe(name, self.stage1_args,
                      lambda net: repair_dem(net, self.smooth_sigma_m, self.max_grade),
                      description)


def recipes() -> dict[str, Recipe]:
    """The networks this script builds, by name.

    Monaco uses the urban type map; Andorra and Bayreuth SUMO's default one
    (mountain roads; country roads and the A9 besides the town), where OSM
    maxspeed tags override it. Bayreuth straddles 50 N: netconvert samples
    each point from the tile that holds it.
    """
    src = {n: NETWORKS_DIR / n / "source" for n in ("monaco", "berlin", "andorra", "bayreuth")}
    monaco = OsmDem(src["monaco"] / "monaco.osm",
                    [src["monaco"] / "N43E007_srtm3v21_voidfilled.tif"], "urban",
                    MONACO_SMOOTH_SIGMA_M, MONACO_MAX_GRADE)
    andorra = OsmDem(src["andorra"] / "andorra.osm.gz", [src["andorra"] / "N42E001.hgt.zip"],
                     "default", ANDORRA_SMOOTH_SIGMA_M, ANDORRA_MAX_GRADE)
    bayreuth = OsmDem(src["bayreuth"] / "north-bayreuth.osm.gz",
                      [src["bayreuth"] / "N49E011.hgt.zip", src["bayreuth"] / "N50E011.hgt.zip"],
                      "default", BAYREUTH_SMOOTH_SIGMA_M, BAYREUTH_MAX_GRADE)
    return {
        "monaco": monaco.recipe(
            "monaco", "OSM Monaco with SRTM3 heights, tunnels/bridges interpolated, smoothed"),
        "berlin": Recipe(
            "berlin",
            lambda work: ["--sumo-net-file", str(src["berlin"] / "osm.net.xml.gz"),
                          *COMMON_CAR_ARGS],
            lambda net: apply_terrain(net, flat),
            "OSM south-east Berlin from SUMO's examples, flat reference (every height 0 m)"),
        "andorra": andorra.recipe(
            "andorra", "OSM Andorra (2013) with void-filled SRTM3 heights, tunnels/bridges "
            "interpolated, smoothed"),
        "bayreuth": bayreuth.recipe(
            "bayreuth", "OSM north Bayreuth (2014) with void-filled SRTM3 heights (two tiles), "
            "tunnels/bridges interpolated, smoothed"),
    }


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
