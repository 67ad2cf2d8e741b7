"""Acceptance: astrometry.net solves the default frame blind, and its
boresight agrees with the truth attitude within 2 arcsec.

Usage: solve_field_test.py STARSIM_BINARY
The solver gets the raw 16-bit FITS mosaic and no hint of position, scale or
orientation. It finds its stars with Source Extractor (solve-field's
--use-source-extractor): its own image2xy fits a 3x3 quadratic to each peak,
and on a raw Bayer mosaic that centroid shifts with the star's colour by
~0.03 px, which moves the solved boresight by 1.3-2.6 arcsec (measured on the
default frame, 2026-12-13); windowed centroids do not have that bias. Its WCS is evaluated at the principal point (FITS pixel =
starsim x_px + 0.5) and compared with the truth JSON's boresight.
"""
import json
import os
import shutil
import sys

import peer_common as pc


def main():
    starsim = sys.argv[1]
    pc.require("solve-field")
    pc.require("source-extractor")
    from astropy.coordinates import SkyCoord
    from astropy.io import fits
    from astropy.wcs import WCS
    import astropy.units as u

    out = pc.render(starsim)
    try:
        fits_path = os.path.join(out, "frame_0000.fits")
        truth = json.load(open(os.path.join(out, "frame_0000_truth.json")))
        wcs_path = pc.solve_field(fits_path, os.path.join(out, "solve"))
        if not wcs_path:
            return pc.report("solve_field", False, ["astrometry.net did not solve the frame"])
        wcs = WCS(fits.getheader(wcs_path))
        cx, cy = truth["camera"]["principal_point_px"]
        ra, dec = wcs.all_pix2world([[cx + 0.5, cy + 0.5]], 1)[0]
        want = SkyCoord(truth["attitude"]["boresight_ra_deg"] * u.deg, truth["attitude"]["boresight_dec_deg"] * u.deg)
        sep = SkyCoord(ra * u.deg, dec * u.deg).separation(want).arcsec
        return pc.report("solve_field", sep < 2.0, [
            f"solved boresight RA {ra:.6f} deg, Dec {dec:.6f} deg",
            f"truth boresight RA {want.ra.deg:.6f} deg, Dec {want.dec.deg:.6f} deg",
            f"separation {sep:.3f} arcsec (limit 2)"])
    finally:
        shutil.rmtree(out, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
