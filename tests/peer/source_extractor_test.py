"""Acceptance: Source Extractor's windowed positions (XWIN_IMAGE, YWIN_IMAGE)
agree with the truth CSV for stars with SNR > 50: mean offset < 0.02 px in x
and in y, RMS < 0.1 px.

Usage: source_extractor_test.py STARSIM_BINARY
Source Extractor puts the centre of the first pixel at 1.0, starsim at 0.5,
so truth x_px = XWIN_IMAGE - 0.5. Saturated, blended or truncated detections
(FLAGS != 0 or FLAGS_WIN != 0) are left out, as a user would.
"""
import os
import shutil
import subprocess
import sys

import peer_common as pc

PARAMS = ["NUMBER", "XWIN_IMAGE", "YWIN_IMAGE", "SNR_WIN", "FLAGS", "FLAGS_WIN"]


def main():
    starsim = sys.argv[1]
    pc.require("source-extractor")
    import numpy as np

    out = pc.render(starsim)
    try:
        with open(os.path.join(out, "params.txt"), "w") as f:
            f.write("\n".join(PARAMS) + "\n")
        config = subprocess.run(["source-extractor", "-dd"], check=True, capture_output=True, text=True).stdout
        with open(os.path.join(out, "default.sex"), "w") as f:
            f.write(config)
        catalog = os.path.join(out, "sources.txt")
        subprocess.run(["source-extractor", os.path.join(out, "frame_0000.fits"), "-c", os.path.join(out, "default.sex"),
                        "-PARAMETERS_NAME", os.path.join(out, "params.txt"), "-CATALOG_NAME", catalog,
                        "-CATALOG_TYPE", "ASCII_HEAD", "-FILTER", "N", "-DETECT_THRESH", "5",
                        "-SATUR_LEVEL", "4000", "-VERBOSE_TYPE", "QUIET"], check=True, cwd=out)
        src = np.atleast_2d(np.loadtxt(catalog))
        truth = pc.read_truth(os.path.join(out, "frame_0000_truth.csv"))
        tx = np.array([t["x_px"] for t in truth])
        ty = np.array([t["y_px"] for t in truth])
        dx, dy = [], []
        for row in src:
            x, y, snr, flags, flags_win = row[1] - 0.5, row[2] - 0.5, row[3], row[4], row[5]
            if snr <= 50 or flags != 0 or flags_win != 0:
                continue
            d = np.hypot(tx - x, ty - y)
            j = int(np.argmin(d))
            if d[j] < 2.0:
                dx.append(x - tx[j])
                dy.append(y - ty[j])
        dx, dy = np.array(dx), np.array(dy)
        n = len(dx)
        if n < 5:
            return pc.report("source_extractor", False, [f"only {n} matched stars with SNR > 50"])
        mean_x, mean_y = dx.mean(), dy.mean()
        rms_x, rms_y = np.sqrt((dx ** 2).mean()), np.sqrt((dy ** 2).mean())
        ok = abs(mean_x) < 0.02 and abs(mean_y) < 0.02 and rms_x < 0.1 and rms_y < 0.1
        return pc.report("source_extractor", ok, [
            f"{n} stars with SNR_WIN > 50 matched within 2 px",
            f"mean offset x {mean_x:+.4f} px, y {mean_y:+.4f} px (limit 0.02)",
            f"rms x {rms_x:.4f} px, y {rms_y:.4f} px (limit 0.1)"])
    finally:
        shutil.rmtree(out, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
