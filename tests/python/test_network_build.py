"""Tests of the DEM inputs and the checks of a network build (scripts/dem.py, srtm.py,
network_build.py) without netconvert; tests/network_build.rs runs whole builds.

Run: .venv/bin/python -m unittest discover -s tests/python -v
"""

import sys
import tempfile
import unittest
from array import array
from pathlib import Path
from unittest import mock

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "scripts"))

import dem  # noqa: E402
import network_build  # noqa: E402
import srtm  # noqa: E402

HALF = 0.5 * srtm.STEP_DEG
MONACO_OSM = REPO / "tests" / "fixtures" / "osm" / "monaco_casino.osm"
ANDORRA_HGT = REPO / "sumo-networks" / "andorra" / "source" / "N42E001.hgt.zip"
MONACO_TIF = REPO / "sumo-networks" / "monaco" / "source" / "N43E007_srtm3v21_voidfilled.tif"


def flat_tile(lat0: int, lon0: int, height: int = 100) -> srtm.Tile:
    """A tile of constant height."""
    return srtm.Tile(lat0, lon0, array("h", [height] * (srtm.SAMPLES * srtm.SAMPLES)))


class Tmp(unittest.TestCase):
    """A temporary folder per test."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = Path(self.tmp.name)

    def tearDown(self):
        self.tmp.cleanup()

    def refused(self, fn, *needles):
        with self.assertRaises(ValueError) as ctx:
            fn()
        for needle in needles:
            self.assertIn(needle, str(ctx.exception))


class DemFiles(Tmp):
    """open_dem: kinds, extents and refusals."""

    def test_plain_and_zipped_srtm_tiles(self):
        raw = self.dir / "N42E001.hgt"
        heights = array("h", [7] * (srtm.SAMPLES * srtm.SAMPLES))
        heights.byteswap()  # big-endian, as in a tile
        raw.write_bytes(heights.tobytes())
        d = dem.open_dem(raw)
        self.assertEqual((d.kind, d.tile), ("hgt", "N42E001"))
        self.assertEqual(d.extent, (1 - HALF, 42 - HALF, 2 + HALF, 43 + HALF))
        self.assertEqual(srtm.read_hgt(raw).heights[12345], 7)
        z = dem.open_dem(ANDORRA_HGT)
        self.assertEqual((z.tile, z.extent), ("N42E001", d.extent))

    def test_bad_tiles_are_refused(self):
        small = self.dir / "N42E001.hgt"
        small.write_bytes(b"\0" * 100)
        self.refused(lambda: dem.open_dem(small), "has 100 bytes", "SRTM1 tiles are not supported")
        named = self.dir / "dem.hgt"
        named.write_bytes(b"\0" * (2 * srtm.SAMPLES * srtm.SAMPLES))
        self.refused(lambda: dem.open_dem(named), "not an SRTM tile name", "position is in its name")
        notzip = self.dir / "N42E001.hgt.zip"
        notzip.write_bytes(b"PK?")
        self.refused(lambda: dem.open_dem(notzip), "is not a zip file")
        self.refused(lambda: dem.open_dem(self.dir / "N1E1.hgt"), "not found")
        other = self.dir / "heights.asc"
        other.write_text("ncols 1")
        self.refused(lambda: dem.open_dem(other), "unsupported format", "SRTM3 tiles")

    def test_geotiff_extent_from_its_tags(self):
        tif = self.dir / "t.tif"
        srtm.write_geotiff(flat_tile(49, 11), tif)
        self.assertEqual(dem.open_dem(tif).extent, (11 - HALF, 49 - HALF, 12 + HALF, 50 + HALF))
        w, s, e, n = dem.open_dem(MONACO_TIF).extent
        self.assertAlmostEqual(w, 7 - HALF, delta=1e-9)
        self.assertAlmostEqual(n, 44 + HALF, delta=1e-9)

    def test_projected_geotiff_and_non_tiff_are_refused(self):
        original = srtm.geotiff_tags

        def projected(tile, offset):
            keys = (1, 1, 0, 2, 1024, 0, 1, 1, 3072, 0, 1, 32632)  # projected, UTM 32N
            return [(t, ty, keys if t == 34735 else v) for t, ty, v in original(tile, offset)]

        tif = self.dir / "utm.tif"
        with mock.patch.object(srtm, "geotiff_tags", projected):
            srtm.write_geotiff(flat_tile(49, 11), tif)
        self.refused(lambda: dem.open_dem(tif), "not in WGS 84 geographic", "gdalwarp")
        fake = self.dir / "fake.tif"
        fake.write_bytes(b"GIF89a..")
        self.refused(lambda: dem.open_dem(fake), "is not a TIFF file")


class Coverage(unittest.TestCase):
    """Which tiles a box needs."""

    def tile(self, lat0, lon0):
        return dem.Dem(Path(f"{srtm.tile_name(lat0, lon0)}.hgt"), "hgt",
                       (lon0 - HALF, lat0 - HALF, lon0 + 1 + HALF, lat0 + 1 + HALF),
                       srtm.tile_name(lat0, lon0))

    def test_tile_names_and_cells(self):
        self.assertEqual(srtm.tile_name(-3, -70), "S03W070")
        self.assertEqual(dem.tile_cells((11.5, 49.97, 11.6, 50.05)), [(49, 11), (50, 11)])
        self.assertEqual(dem.tile_cells((7.4, 43.7, 7.5, 44.0)), [(43, 7)])

    def test_the_missing_tile_is_named(self):
        box = (11.5, 49.97, 11.6, 50.05)
        self.assertEqual(dem.missing_tiles(box, [self.tile(49, 11)]), ["N50E011"])
        self.assertEqual(dem.missing_tiles(box, [self.tile(49, 11), self.tile(50, 11)]), [])
        with self.assertRaises(ValueError) as ctx:
            dem.check_coverage(box, [self.tile(49, 11)], "OSM file x.osm")
        self.assertIn("needs N50E011.hgt", str(ctx.exception))
        with self.assertRaises(ValueError) as ctx:
            dem.check_coverage(box, [self.tile(49, 11)] * 2, "x")
        self.assertIn("N49E011 given more than once", str(ctx.exception))


class Inputs(Tmp):
    """network_build: the extract's extent and the checks before netconvert."""

    def test_extent_of_the_roads_of_the_snippet(self):
        w, s, e, n = network_build.osm_extent(MONACO_OSM)
        self.assertTrue(7.41 < w < e < 7.44 and 43.73 < s < n < 43.75, (w, s, e, n))

    def test_unreadable_extracts_are_refused(self):
        bad = self.dir / "x.osm"
        bad.write_text("<osm><node id='1' lat='1' lon='2'></osm>")
        self.refused(lambda: network_build.osm_extent(bad), "x.osm", "line 1", "not well-formed")
        bad.write_text("<routes/>")
        self.refused(lambda: network_build.osm_extent(bad), "root element <routes>")
        bad.write_text("<osm><node id='1' lat='1' lon='2'/><way id='2'><nd ref='1'/>"
                       "<tag k='highway' v='footway'/></way></osm>")
        self.refused(lambda: network_build.osm_extent(bad), "has no roads")

    def test_names_settings_and_existing_outputs_are_checked(self):
        check = network_build.check_inputs
        out = self.dir / "out"
        for args, needle in (((MONACO_OSM, out, "a b", 40, 14, "default"), "network name 'a b'"),
                             ((MONACO_OSM, out, "a", 0, 14, "default"), "smooth_sigma_m 0"),
                             ((MONACO_OSM, out, "a", 40, 51, "default"), "max_grade_pct 51"),
                             ((MONACO_OSM, out, "a", 40, 14, "rural"), "type_map 'rural'"),
                             ((REPO / "README.md", out, "a", 40, 14, "default"), "OSM XML")):
            self.refused(lambda: check(*args), needle)
        out.mkdir()
        (out / "PROVENANCE.md").write_text("older")
        self.refused(lambda: network_build.output_paths(out, "a", False), "PROVENANCE.md", "--force")
        self.assertEqual(network_build.output_paths(out, "a", True)["net"], out / "a.net.xml.gz")


if __name__ == "__main__":
    unittest.main()
