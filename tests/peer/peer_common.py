"""Shared helpers for the peer tests: independent tools judge starsim's frames.

Each test renders a scenario with the starsim binary into a temporary folder,
runs an outside tool on the files and compares with the truth files. A missing
tool skips the test (exit 77) on a developer machine and fails it under CI.
"""
import csv
import os
import shutil
import subprocess
import sys
import tempfile

SKIP = 77


def require(tool):
    if shutil.which(tool) is None:
        msg = f"{tool} not found (Debian packages: see scripts/install_deps.sh)"
        if os.environ.get("CI"):
            sys.exit("FAIL: " + msg)
        print("SKIP: " + msg)
        sys.exit(SKIP)


def render(starsim, scenario_text=None, extra_args=()):
    """Renders a scenario (the embedded default when None); returns the folder."""
    out = tempfile.mkdtemp(prefix="starsim_peer_")
    args = [starsim, "render", "-o", out, *extra_args]
    if scenario_text is not None:
        path = os.path.join(out, "scenario.yaml")
        with open(path, "w") as f:
            f.write(scenario_text)
        args.insert(2, path)
    subprocess.run(args, check=True)
    return out


def read_truth(path):
    """Rows of a truth CSV as dicts of floats (the id column stays int)."""
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    out = []
    for r in rows:
        out.append({k: (float(v) if v not in ("", None) else float("nan")) for k, v in r.items()})
    return out


def solve_field(fits_path, work_dir, cpulimit_s=300, extra_args=(), check=True):
    """astrometry.net's solve-field on one FITS (its stars from Source
    Extractor), output in work_dir; returns the .wcs path, or None when it
    did not solve."""
    os.makedirs(work_dir, exist_ok=True)
    subprocess.run(["solve-field", "--overwrite", "--no-plots", "--cpulimit", str(cpulimit_s),
                    "--use-source-extractor", "--source-extractor-path", shutil.which("source-extractor"),
                    *extra_args, "--dir", work_dir, "--new-fits", "none", fits_path],
                   check=check, stdout=subprocess.DEVNULL, stderr=None if check else subprocess.DEVNULL)
    wcs_path = os.path.join(work_dir, os.path.basename(fits_path).replace(".fits", ".wcs"))
    return wcs_path if os.path.exists(wcs_path) else None


def report(name, ok, lines):
    for line in lines:
        print(f"{name}: {line}")
    print(f"{name}: {'PASS' if ok else 'FAIL'}")
    return 0 if ok else 1
