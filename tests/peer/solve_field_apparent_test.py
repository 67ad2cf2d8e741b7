"""Acceptance (issue 19, 3): astrometry.net's blind solution of an
apparent-place frame differs from the truth attitude by the computed
apparent-minus-catalog shift of the boresight, within 1 arcsec.

Usage: solve_field_apparent_test.py STARSIM_BINARY
The frame is the embedded default scenario (scenarios/default_sky.yaml) seen
from a 550-km orbit on 2025-12-21 with apparent places drawn. astrometry.net's
index is Tycho-2 at J2000 without aberration, so its solution should land on
the truth JSON's observation.boresight.catalog_ra/dec_deg (the ICRS direction
seen at the boresight), about 20 arcsec from the truth attitude's boresight:
an independent check of the whole chain (time, orbit, aberration, rendering).
Solved as in solve_field_test.py (Source Extractor centroids, WCS at the
principal point) but with a SIP polynomial of order 3 (--tweak-order 3): the
lens's barrel distortion (W311) is cubic, and with astrometry.net's default
order 2 the solved centre lands 1.28 arcsec from the computed direction (and
0.28 arcsec from the truth with catalog places drawn). A least-squares fit of
the truth's pixel positions to catalog places shows the same: polynomial order
1-2 moves the centre by 2.2-2.6 arcsec, order 3 by 0.017 arcsec (measured
2026-12-18). With order 3 it lands 0.58 arcsec from the computed direction.
"""
import json
import os
import shutil
import sys

import peer_common as pc

EXTRA = """observation: {utc: "2025-12-21T06:30:00Z"}
observer: {model: circular_orbit, altitude_km: 550, inclination_deg: 97.6, raan_deg: 80, argument_of_latitude_deg: 0}
apparent_place: true
"""


def main():
    starsim = sys.argv[1]
    pc.require("solve-field")
    pc.require("source-extractor")
    from astropy.coordinates import SkyCoord
    from astropy.io import fits
    from astropy.wcs import WCS
    import astropy.units as u

    default = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scenarios", "default_sky.yaml")
    out = pc.render(starsim, open(default).read() + EXTRA)
    try:
        fits_path = os.path.join(out, "frame_0000.fits")
        truth = json.load(open(os.path.join(out, "frame_0000_truth.json")))
        wcs_path = pc.solve_field(fits_path, os.path.join(out, "solve"), extra_args=("--tweak-order", "3"))
        if not wcs_path:
            return pc.report("solve_field_apparent", False, ["astrometry.net did not solve the frame"])
        wcs = WCS(fits.getheader(wcs_path))
        cx, cy = truth["camera"]["principal_point_px"]
        ra, dec = wcs.all_pix2world([[cx + 0.5, cy + 0.5]], 1)[0]
        solved = SkyCoord(ra * u.deg, dec * u.deg)
        b = truth["observation"]["boresight"]
        attitude = SkyCoord(truth["attitude"]["boresight_ra_deg"] * u.deg, truth["attitude"]["boresight_dec_deg"] * u.deg)
        catalog = SkyCoord(b["catalog_ra_deg"] * u.deg, b["catalog_dec_deg"] * u.deg)
        shift = b["apparent_minus_catalog_arcsec"]
        off_attitude = solved.separation(attitude).arcsec
        off_catalog = solved.separation(catalog).arcsec
        ok = off_catalog < 1.0 and abs(off_attitude - shift) < 1.0
        return pc.report("solve_field_apparent", ok, [
            f"solved boresight RA {ra:.6f} deg, Dec {dec:.6f} deg",
            f"truth attitude boresight (apparent) {attitude.ra.deg:.6f}, {attitude.dec.deg:.6f} deg;"
            f" computed catalog direction there {catalog.ra.deg:.6f}, {catalog.dec.deg:.6f} deg",
            f"solved - truth attitude {off_attitude:.3f} arcsec; computed shift {shift:.3f} arcsec;"
            f" solved - computed catalog direction {off_catalog:.3f} arcsec (limit 1)"])
    finally:
        shutil.rmtree(out, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
