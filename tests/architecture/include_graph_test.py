#!/usr/bin/env python3
"""The include graph of the libraries (docs/design.md, folder table):

    app -> studies -> scenarios -> {sim, calib} -> {detector, optics} -> core

A folder includes only itself and what lies below it on that chain; calib
never includes sim (the same calibration code runs on captured frames), and
detector and optics do not include each other. Reads every #include "..."
line of the library folders; exits 1 naming each include against the
direction.
"""
import os
import re
import sys

BELOW = {
    "core": set(),
    "optics": {"core"},
    "detector": {"core"},
    "sim": {"detector", "optics", "core"},
    "calib": {"detector", "optics", "core"},
    "scenarios": {"sim", "calib", "detector", "optics", "core"},
    "studies": {"scenarios", "sim", "calib", "detector", "optics", "core"},
    "app": {"studies", "scenarios", "sim", "calib", "detector", "optics", "core"},
}
INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"/]+)/[^"]+"')


def violations(root):
    found = []
    for folder, allowed in BELOW.items():
        base = os.path.join(root, folder)
        for dirpath, _, names in os.walk(base):
            for name in sorted(names):
                if not name.endswith((".h", ".cc", ".in", ".S")):
                    continue
                path = os.path.join(dirpath, name)
                with open(path, encoding="utf-8") as f:
                    for number, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        target = m.group(1)
                        if target in BELOW and target != folder and target not in allowed:
                            found.append(f"{os.path.relpath(path, root)}:{number}: {folder} -> {target}")
    return found


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.environ.get("STARSIM_SOURCE_DIR", ".")
    missing = [f for f in BELOW if not os.path.isdir(os.path.join(root, f))]
    if missing:
        print("include_graph: missing library folders: " + ", ".join(missing))
        return 1
    bad = violations(root)
    for line in bad:
        print("include against the design's direction: " + line)
    print(f"include_graph: {len(bad)} include(s) against the direction")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
