"""Issue 20, acceptance 5: the same frames solved blind by starsim's
lost-in-space solver (`starsim solve`) and by astrometry.net (`solve-field`,
Tycho-2 index 10-19), side by side: solve rate, boresight (cross-boresight)
and roll error against the truth, and time per frame.

Usage: star_id_peer_test.py STARSIM_BINARY [--frames N] [--keep DIR]
Frames: `starsim dataset` of the default scenario at N attitudes uniform on
the sphere (seed 2020), FITS + truth. solve-field gets the raw FITS and no
hint (as tests/peer/solve_field_test.py, Source Extractor centroids); its WCS
is read at the principal point (FITS pixel = starsim x_px + 0.5) and its roll
is the position angle of image +y there. starsim solves twice: with the
camera as rendered (the Seidel lens's W311 barrel distortion, -8.2 px at the
corner, known to the solver as a calibrated tracker would know it) and with
--ignore-distortion (a distortion-free camera: ~2 px residuals). The test
(10 frames) passes when starsim solves every frame astrometry.net solves,
and at least 9 of 10, with a boresight error below 3 arcsec (the predicted
1σ per axis is ~0.25 arcsec), and neither starsim run identifies a frame
wrongly (error > 0.1 deg).
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

import peer_common as pc

CPULIMIT = "20"  # CPU seconds solve-field may spend on one frame

DATASET = """kind: dataset
seed: 2020
frames: {frames}
base: default
formats: [fits, truth]
sweep:
  - key: attitude
    uniform_sphere: true
"""


def sep_arcsec(ra1, dec1, ra2, dec2):
    r = math.radians
    c = (math.sin(r(dec1)) * math.sin(r(dec2)) + math.cos(r(dec1)) * math.cos(r(dec2)) * math.cos(r(ra1 - ra2)))
    return math.degrees(math.acos(max(-1.0, min(1.0, c)))) * 3600


def roll_diff_arcsec(a, b):
    d = (a - b + 180) % 360 - 180
    return abs(d) * 3600


def astrometry_net(fits_path, work, cx, cy):
    from astropy.coordinates import SkyCoord
    from astropy.io import fits
    from astropy.wcs import WCS
    import astropy.units as u
    t0 = time.time()
    wcs_path = pc.solve_field(fits_path, work, CPULIMIT, check=False)
    dt = time.time() - t0
    if not wcs_path:
        return None, dt
    wcs = WCS(fits.getheader(wcs_path))
    (ra, dec), (ra2, dec2) = wcs.all_pix2world([[cx + 0.5, cy + 0.5], [cx + 0.5, cy + 50.5]], 1)
    c0, c1 = SkyCoord(ra * u.deg, dec * u.deg), SkyCoord(ra2 * u.deg, dec2 * u.deg)
    return (float(ra), float(dec), float(c0.position_angle(c1).deg) % 360), dt


def summary(name, rows):
    solved = [r for r in rows if r is not None]
    good = [r for r in solved if r[0] < 360]
    def rms(v):
        return math.sqrt(sum(x * x for x in v) / len(v)) if v else float("nan")
    def p99(v):
        return sorted(v)[min(len(v) - 1, int(0.99 * len(v)))] if v else float("nan")
    cross = [r[0] for r in good]
    roll = [r[1] for r in good]
    return (f"{name}: solved {len(good)}/{len(rows)} (false {len(solved) - len(good)}); boresight error RMS "
            f"{rms(cross):.2f} arcsec, p99 {p99(cross):.2f}; roll error RMS {rms(roll):.1f} arcsec, p99 {p99(roll):.1f}")


def main():
    starsim = sys.argv[1]
    frames = int(sys.argv[sys.argv.index("--frames") + 1]) if "--frames" in sys.argv else 10
    keep = sys.argv[sys.argv.index("--keep") + 1] if "--keep" in sys.argv else None
    pc.require("solve-field")
    pc.require("source-extractor")
    out = keep or tempfile.mkdtemp(prefix="starsim_peer_")
    try:
        with open(os.path.join(out, "dataset.yaml"), "w") as f:
            f.write(DATASET.format(frames=frames))
        subprocess.run([starsim, "dataset", os.path.join(out, "dataset.yaml"), "-o", os.path.join(out, "ds")],
                       check=True, stdout=subprocess.DEVNULL)
        frame_dir = os.path.join(out, "ds", "frames")
        t0 = time.time()
        subprocess.run([starsim, "solve", "--frames", frame_dir, "-o", os.path.join(out, "solve")], check=True,
                       stdout=subprocess.DEVNULL)
        starsim_wall = time.time() - t0
        subprocess.run([starsim, "solve", "--frames", frame_dir, "--ignore-distortion", "-o", os.path.join(out, "solve_nd")],
                       check=True, stdout=subprocess.DEVNULL)
        ours = {j["file"]: j for j in json.load(open(os.path.join(out, "solve", "solve.json")))}
        ours_nd = {j["file"]: j for j in json.load(open(os.path.join(out, "solve_nd", "solve.json")))}

        def score(j, att):
            if not j["solved"]:
                return None
            e = sep_arcsec(j["ra_deg"], j["dec_deg"], att["boresight_ra_deg"], att["boresight_dec_deg"])
            return (e, roll_diff_arcsec(j["roll_deg"], att["roll_deg"])) if e < 360 else (1e9, 0)

        rows_s, rows_nd, rows_a, t_s, t_d, t_a = [], [], [], [], [], []
        for name in sorted(ours):
            truth = json.load(open(os.path.join(frame_dir, name.replace(".fits", "_truth.json"))))
            att = truth["attitude"]
            cx, cy = truth["camera"]["principal_point_px"]
            j = ours[name]
            t_s.append(j["solve_s"]), t_d.append(j["detect_centroid_s"])
            rows_s.append(score(j, att))
            rows_nd.append(score(ours_nd[name], att))
            a, dt = astrometry_net(os.path.join(frame_dir, name), os.path.join(out, "anet", name[:-5]), cx, cy)
            t_a.append(dt)
            if a is None:
                rows_a.append(None)
            else:
                e = sep_arcsec(a[0], a[1], att["boresight_ra_deg"], att["boresight_dec_deg"])
                rows_a.append((e, roll_diff_arcsec(a[2], att["roll_deg"])) if e < 360 else (1e9, 0))
        med = lambda v: sorted(v)[len(v) // 2]
        lines = [summary("starsim solve", rows_s), summary("starsim solve --ignore-distortion", rows_nd),
                 summary("astrometry.net", rows_a),
                 f"starsim: identification + attitude median {1e3 * med(t_s):.2f} ms, detection + centroids median "
                 f"{1e3 * med(t_d):.0f} ms per frame; whole command {starsim_wall:.1f} s for {len(t_s)} frames",
                 f"astrometry.net: solve-field median {med(t_a):.1f} s per frame (wall, cpulimit {CPULIMIT} s)"]
        both = all(s is not None for s, a in zip(rows_s, rows_a) if a is not None)
        ok_s = [r for r in rows_s if r is not None and r[0] < 3]
        wrong = [r for r in rows_s + rows_nd if r is not None and r[0] > 360]
        ok = both and len(ok_s) >= math.ceil(0.9 * len(rows_s)) and not wrong
        return pc.report("star_id_peer", ok, lines)
    finally:
        if not keep:
            shutil.rmtree(out, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
