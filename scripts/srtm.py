"""SRTM3 tiles: read a .hgt (or zipped .hgt), fill its voids, write a GeoTIFF netconvert reads.

An SRTM3 tile `NyyExxx.hgt` holds 1201 x 1201 big-endian int16 heights (m) on a
3 arc-second grid, rows from north to south; sample (r, c) lies at
lat = yy + 1 - r/1200, lon = xxx + c/1200; -32768 marks a void.

netconvert `--heightmap.geotiff` rejects the raw .hgt (GDAL reports its band as
"Undefined", netconvert wants a Gray band) and reads int16 without a nodata
mask, so the voids must be filled and the tile re-written as a GeoTIFF.
Pure Python (no GDAL, no numpy): the tile is small.
"""

from __future__ import annotations

import re
import struct
import zipfile
from array import array
from dataclasses import dataclass
from pathlib import Path

VOID = -32768
SAMPLES = 1201
STEP_DEG = 1.0 / 1200.0


@dataclass
class Tile:
    """One SRTM3 tile: heights row-major from the north-west corner, and its corner."""
    lat0: int                 # southern edge (integer degrees)
    lon0: int                 # western edge (integer degrees)
    heights: array            # int16, SAMPLES * SAMPLES, VOID = no data

    def voids(self) -> int:
        """Number of void samples."""
        return sum(1 for v in self.heights if v == VOID)


def tile_corner(name: str) -> tuple[int, int]:
    """(lat0, lon0) from a tile name like `N42E001.hgt` (S and W are negative)."""
    m = re.fullmatch(r"([NS])(\d{2})([EW])(\d{3})\.hgt", name)
    if not m:
        raise ValueError(f"{name!r} is not an SRTM tile name like N42E001.hgt")
    lat = int(m.group(2)) * (1 if m.group(1) == "N" else -1)
    lon = int(m.group(4)) * (1 if m.group(3) == "E" else -1)
    return lat, lon


def tile_name(lat0: int, lon0: int) -> str:
    """The tile name `NyyExxx` of the tile with south-west corner (lat0, lon0)."""
    return f"{'N' if lat0 >= 0 else 'S'}{abs(lat0):02d}{'E' if lon0 >= 0 else 'W'}{abs(lon0):03d}"


def hgt_member(path: Path) -> str:
    """The name of the single .hgt member of a zip file."""
    with zipfile.ZipFile(path) as zf:
        members = [n for n in zf.namelist() if n.endswith(".hgt")]
    if len(members) != 1:
        raise ValueError(f"{path}: expected one .hgt member, found {members}")
    return members[0]


def read_hgt(path: Path) -> Tile:
    """Read an SRTM3 tile from a `.hgt` file or the single .hgt member of a `.hgt.zip`.

    The tile's position comes from its name (`N42E001.hgt`: the member's name
    in a zip, the file's name otherwise).
    """
    path = Path(path)
    if path.name.endswith(".zip"):
        member = hgt_member(path)
        with zipfile.ZipFile(path) as zf:
            raw = zf.read(member)
    else:
        member, raw = path.name, path.read_bytes()
    if len(raw) != 2 * SAMPLES * SAMPLES:
        raise ValueError(f"{path}: {member} has {len(raw)} bytes, an SRTM3 tile (3 arc-second, "
                         f"{SAMPLES} x {SAMPLES}) has {2 * SAMPLES * SAMPLES}; SRTM1 (1 arc-second) "
                         f"tiles are not supported")
    heights = array("h")
    heights.frombytes(raw)
    if heights.itemsize != 2:
        raise RuntimeError("array('h') is not 16 bit on this platform")
    if struct.pack("=h", 1) == struct.pack("<h", 1):
        heights.byteswap()  # .hgt is big-endian
    lat0, lon0 = tile_corner(Path(member).name)
    return Tile(lat0, lon0, heights)


def neighbours(i: int) -> list[int]:
    """Indices of the up to 8 neighbours of sample i."""
    r, c = divmod(i, SAMPLES)
    return [(r + dr) * SAMPLES + c + dc for dr in (-1, 0, 1) for dc in (-1, 0, 1)
            if (dr or dc) and 0 <= r + dr < SAMPLES and 0 <= c + dc < SAMPLES]


def fill_voids(tile: Tile) -> int:
    """Fill every void by iterative 8-neighbour mean; return the number of iterations.

    Each iteration gives every void with at least one known neighbour the mean
    of its known neighbours (known before the iteration, earlier fills kept as
    floats); voids fill from their rim inwards. The filled values are rounded to
    integer metres (round half to even) at the end; other samples are unchanged.
    This reproduces the void-filled Monaco tile (N43E007) bit for bit.
    """
    known: dict[int, float] = {}
    todo = {i for i, v in enumerate(tile.heights) if v == VOID}
    if len(todo) == len(tile.heights):
        raise ValueError("the tile has no data at all")
    value = lambda j: known.get(j, tile.heights[j])  # noqa: E731
    iterations = 0
    while todo:
        iterations += 1
        new = {}
        for i in todo:
            vals = [value(j) for j in neighbours(i) if j in known or tile.heights[j] != VOID]
            if vals:
                new[i] = sum(vals) / len(vals)
        known.update(new)
        todo -= set(new)
    for i, z in known.items():
        tile.heights[i] = round(z)
    return iterations


# GeoTIFF tags: (tag, TIFF type, values). Types: 3 SHORT, 4 LONG, 12 DOUBLE.
def geotiff_tags(tile: Tile, data_offset: int) -> list[tuple[int, int, tuple]]:
    """The IFD entries of an uncompressed int16 Gray GeoTIFF of the tile (EPSG:4326).

    Pixel-is-area: pixel (0, 0) spans lon0 - step/2 .. lon0 + step/2 and its
    upper edge is lat0 + 1 + step/2, as GDAL reads the .hgt itself.
    """
    row_bytes = 2 * SAMPLES
    origin_lon = tile.lon0 - 0.5 * STEP_DEG
    origin_lat = tile.lat0 + 1 + 0.5 * STEP_DEG
    geokeys = (1, 1, 0, 3,          # version 1.1.0, 3 keys
               1024, 0, 1, 2,       # GTModelType = geographic
               1025, 0, 1, 1,       # GTRasterType = pixel is area
               2048, 0, 1, 4326)    # GeographicType = WGS 84
    return [
        (256, 3, (SAMPLES,)), (257, 3, (SAMPLES,)), (258, 3, (16,)), (259, 3, (1,)),
        (262, 3, (1,)),  # photometric: min-is-black (Gray)
        (273, 4, tuple(data_offset + r * row_bytes for r in range(SAMPLES))),
        (277, 3, (1,)), (278, 3, (1,)), (279, 4, (row_bytes,) * SAMPLES), (284, 3, (1,)),
        (339, 3, (2,)),  # sample format: signed integer
        (33550, 12, (STEP_DEG, STEP_DEG, 0.0)),
        (33922, 12, (0.0, 0.0, 0.0, origin_lon, origin_lat, 0.0)),
        (34735, 3, geokeys),
    ]


def write_geotiff(tile: Tile, path: Path) -> None:
    """Write the tile as a little-endian, uncompressed, one-row-per-strip GeoTIFF."""
    pixels = array("h", tile.heights)
    if struct.pack("=h", 1) != struct.pack("<h", 1):
        pixels.byteswap()
    data = pixels.tobytes()
    data_offset = 8
    ifd_offset = data_offset + len(data)
    tags = geotiff_tags(tile, data_offset)
    fmt = {3: "H", 4: "I", 12: "d"}
    size = {3: 2, 4: 4, 12: 8}
    extra_offset = ifd_offset + 2 + 12 * len(tags) + 4
    entries, extra = b"", b""
    for tag, typ, values in tags:
        payload = struct.pack(f"<{len(values)}{fmt[typ]}", *values)
        if len(payload) <= 4:
            field = payload.ljust(4, b"\0")
        else:
            field = struct.pack("<I", extra_offset + len(extra))
            extra += payload + b"\0" * (len(payload) % 2)
        entries += struct.pack("<HHI", tag, typ, len(values)) + field
        assert size[typ] * len(values) == len(payload)
    ifd = struct.pack("<H", len(tags)) + entries + struct.pack("<I", 0)
    path.write_bytes(b"II*\0" + struct.pack("<I", ifd_offset) + data + ifd + extra)


def void_filled_geotiff(hgt: Path, out: Path) -> tuple[int, int]:
    """Read `hgt` (.hgt or .hgt.zip), fill its voids, write `out`; return (voids, iterations)."""
    tile = read_hgt(hgt)
    voids = tile.voids()
    iterations = fill_voids(tile)
    write_geotiff(tile, out)
    return voids, iterations
