"""DEM files of a network build: SRTM3 tiles and GeoTIFFs, their extent and coverage.

Accepted inputs:
- SRTM3 tiles `NyyExxx.hgt` or `NyyExxx.hgt.zip` (3 arc-second, 1201 x 1201
  int16; the position is in the tile's name). netconvert cannot read them:
  they are void-filled and written as GeoTIFFs into the build folder
  (scripts/srtm.py).
- GeoTIFFs in WGS 84 geographic coordinates (EPSG:4326), given to netconvert
  as they are (its `--heightmap.geotiff` samples them through GDAL; voids are
  not filled). Only the extent is read here, from the TIFF tags
  (ImageWidth/Length, ModelPixelScale, ModelTiepoint, GeoKeyDirectory).

`check_coverage` refuses DEM files that leave part of an extract's bounding
box without heights and names the SRTM tiles that would cover it.
"""

from __future__ import annotations

import math
import struct
import sys
import zipfile
from dataclasses import dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from srtm import (  # noqa: E402
    SAMPLES, STEP_DEG, hgt_member, tile_corner, tile_name, void_filled_geotiff)

HGT_SUFFIXES = (".hgt", ".hgt.zip")
TIFF_SUFFIXES = (".tif", ".tiff")
SUPPORTED = ("SRTM3 tiles (NyyExxx.hgt, NyyExxx.hgt.zip) and GeoTIFFs in WGS 84 "
             "(EPSG:4326; .tif, .tiff)")
# TIFF tags read for the extent, and the GeoKeys checked.
TAG_WIDTH, TAG_HEIGHT = 256, 257
TAG_PIXEL_SCALE, TAG_TIEPOINT, TAG_GEOKEYS = 33550, 33922, 34735
KEY_MODEL_TYPE, KEY_RASTER_TYPE, KEY_GEOGRAPHIC_TYPE = 1024, 1025, 2048
MODEL_GEOGRAPHIC, RASTER_PIXEL_IS_POINT, EPSG_WGS84 = 2, 2, 4326
# TIFF field types read: SHORT, LONG, DOUBLE (format, size in bytes).
TIFF_TYPES = {3: ("H", 2), 4: ("I", 4), 12: ("d", 8)}


@dataclass(frozen=True)
class Dem:
    """One DEM file: its kind, extent (degrees, west south east north) and SRTM tile."""
    path: Path
    kind: str                                    # "hgt" or "geotiff"
    extent: tuple[float, float, float, float]
    tile: str | None = None                      # NyyExxx of an SRTM tile

    def covers(self, box: tuple[float, float, float, float]) -> bool:
        """True when the rectangle (west, south, east, north) lies inside the extent."""
        w, s, e, n = self.extent
        return w <= box[0] and s <= box[1] and box[2] <= e and box[3] <= n


def open_dem(path) -> Dem:
    """Classify a DEM file and read its extent; ValueError names the file and the fix."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"DEM file {path} not found")
    name = path.name.lower()
    if name.endswith(HGT_SUFFIXES):
        return open_hgt(path)
    if name.endswith(TIFF_SUFFIXES):
        return Dem(path, "geotiff", geotiff_extent(path))
    raise ValueError(f"DEM file {path}: unsupported format; supported are {SUPPORTED}")


def open_hgt(path: Path) -> Dem:
    """An SRTM3 tile: its position from its name, its size checked."""
    try:
        if path.name.lower().endswith(".zip"):
            member = hgt_member(path)
            with zipfile.ZipFile(path) as zf:
                size = zf.getinfo(member).file_size
        else:
            member, size = path.name, path.stat().st_size
    except zipfile.BadZipFile:
        raise ValueError(f"DEM file {path} is not a zip file") from None
    if size != 2 * SAMPLES * SAMPLES:
        raise ValueError(f"DEM file {path}: {member} has {size} bytes, an SRTM3 tile has "
                         f"{2 * SAMPLES * SAMPLES} (SRTM1 tiles are not supported)")
    try:
        lat0, lon0 = tile_corner(Path(member).name)
    except ValueError as exc:
        raise ValueError(f"DEM file {path}: {exc} (an SRTM tile's position is in its name)") \
            from None
    half = 0.5 * STEP_DEG
    return Dem(path, "hgt", (lon0 - half, lat0 - half, lon0 + 1 + half, lat0 + 1 + half),
               tile_name(lat0, lon0))


def tiff_tags(path: Path, wanted: set[int]) -> dict[int, tuple]:
    """The values of the `wanted` tags of the first IFD of a (classic) TIFF file."""
    with open(path, "rb") as fh:
        head = fh.read(8)
        order = {b"II": "<", b"MM": ">"}.get(head[:2])
        if order is None or len(head) < 8:
            raise ValueError(f"DEM file {path} is not a TIFF file")
        magic, ifd = struct.unpack(f"{order}HI", head[2:8])
        if magic != 42:
            kind = "a BigTIFF" if magic == 43 else "not a TIFF file"
            raise ValueError(f"DEM file {path} is {kind}; supported are {SUPPORTED}")
        fh.seek(ifd)
        (count,) = struct.unpack(f"{order}H", fh.read(2))
        entries = fh.read(12 * count)
        tags = {}
        for k in range(count):
            tag, typ, n = struct.unpack(f"{order}HHI", entries[12 * k:12 * k + 8])
            if tag not in wanted or typ not in TIFF_TYPES:
                continue
            fmt, size = TIFF_TYPES[typ]
            raw = entries[12 * k + 8:12 * k + 12]
            if size * n > 4:
                fh.seek(struct.unpack(f"{order}I", raw)[0])
                raw = fh.read(size * n)
            tags[tag] = struct.unpack(f"{order}{n}{fmt}", raw[:size * n])
    return tags


def geotiff_extent(path: Path) -> tuple[float, float, float, float]:
    """(west, south, east, north) in degrees of a GeoTIFF in WGS 84 geographic coordinates.

    west = x - i * sx and north = y + j * sy from the tiepoint (i, j) -> (x, y)
    and the pixel scale (sx, sy); half a pixel further out for pixel-is-point.
    """
    tags = tiff_tags(path, {TAG_WIDTH, TAG_HEIGHT, TAG_PIXEL_SCALE, TAG_TIEPOINT, TAG_GEOKEYS})
    missing = [n for t, n in ((TAG_PIXEL_SCALE, "ModelPixelScale"), (TAG_TIEPOINT, "ModelTiepoint"),
                              (TAG_GEOKEYS, "GeoKeyDirectory"), (TAG_WIDTH, "ImageWidth"),
                              (TAG_HEIGHT, "ImageLength")) if t not in tags]
    if missing:
        raise ValueError(f"DEM file {path}: not a GeoTIFF with a tiepoint and a pixel scale "
                         f"(no {', '.join(missing)} tag)")
    raw = tags[TAG_GEOKEYS]
    keys = {raw[i]: raw[i + 3] for i in range(4, len(raw) - 3, 4) if raw[i + 1] == 0}
    if keys.get(KEY_MODEL_TYPE) != MODEL_GEOGRAPHIC or \
            keys.get(KEY_GEOGRAPHIC_TYPE, EPSG_WGS84) != EPSG_WGS84:
        raise ValueError(f"DEM file {path}: not in WGS 84 geographic coordinates (EPSG:4326); "
                         f"reproject it (e.g. gdalwarp -t_srs EPSG:4326) or use SRTM .hgt tiles")
    sx, sy = tags[TAG_PIXEL_SCALE][:2]
    i, j, _, x, y, _ = tags[TAG_TIEPOINT][:6]
    west, north = x - i * sx, y + j * sy
    if keys.get(KEY_RASTER_TYPE) == RASTER_PIXEL_IS_POINT:
        west, north = west - 0.5 * sx, north + 0.5 * sy
    return (west, north - tags[TAG_HEIGHT][0] * sy, west + tags[TAG_WIDTH][0] * sx, north)


def tile_cells(box: tuple[float, float, float, float]) -> list[tuple[int, int]]:
    """(lat0, lon0) of the 1-degree SRTM cells the box (west, south, east, north) touches."""
    w, s, e, n = box
    lats = range(math.floor(s), max(math.floor(s), math.ceil(n) - 1) + 1)
    lons = range(math.floor(w), max(math.floor(w), math.ceil(e) - 1) + 1)
    return [(lat, lon) for lat in lats for lon in lons]


def missing_tiles(box: tuple[float, float, float, float], dems: list[Dem]) -> list[str]:
    """Names of the SRTM cells whose part of the box no single DEM file covers."""
    out = []
    for lat0, lon0 in tile_cells(box):
        part = (max(box[0], lon0), max(box[1], lat0), min(box[2], lon0 + 1), min(box[3], lat0 + 1))
        if not any(d.covers(part) for d in dems):
            out.append(tile_name(lat0, lon0))
    return out


def check_coverage(box: tuple[float, float, float, float], dems: list[Dem], what: str) -> None:
    """Raise ValueError naming the missing tiles when the DEM files do not cover `box`."""
    tiles = [d.tile for d in dems if d.tile]
    twice = sorted({t for t in tiles if tiles.count(t) > 1})
    if twice:
        raise ValueError(f"DEM tile {', '.join(twice)} given more than once")
    missing = missing_tiles(box, dems)
    if missing:
        w, s, e, n = box
        given = ", ".join(d.path.name for d in dems)
        raise ValueError(f"the DEM files ({given}) do not cover the roads of {what} "
                         f"(longitude {w:.4f} to {e:.4f}, latitude {s:.4f} to {n:.4f}): needs "
                         f"{', '.join(t + '.hgt' for t in missing)} (SRTM3 tiles; or a GeoTIFF "
                         f"covering that part)")


def heightmaps(dems: list[Dem], work: Path) -> list[str]:
    """The files netconvert samples: void-filled GeoTIFFs of the tiles, GeoTIFFs as given."""
    out = []
    for d in dems:
        if d.kind == "hgt":
            tif = work / f"{d.tile}_voidfilled.tif"
            void_filled_geotiff(d.path, tif)
            out.append(str(tif))
        else:
            out.append(str(d.path))
    return out
