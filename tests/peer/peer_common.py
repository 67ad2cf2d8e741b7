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


def report(name, ok, lines):
    for line in lines:
        print(f"{name}: {line}")
    print(f"{name}: {'PASS' if ok else 'FAIL'}")
    return 0 if ok else 1
