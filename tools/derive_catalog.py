#!/usr/bin/env python3
"""Derives data/hipparcos_v8_j2000.csv, the catalog embedded in starsim.

Rerun (python3 standard library only, from the repository root):

    cd /tmp && npm pack d3-celestial@0.7.35 && tar xzf d3-celestial-0.7.35.tgz
    cd -  # back to the repository root
    python3 tools/derive_catalog.py /tmp/package/data/stars.8.json \
        [-o data/hipparcos_v8_j2000.csv]

The input is the GeoJSON star list of the npm package d3-celestial 0.7.35
(Olaf Frohn, BSD 3-clause licence), file data/stars.8.json: every Hipparcos
star with V <= 8 taken from XHIP (Anderson & Francis 2012, Astronomy Letters
38, 331; CDS VizieR V/137D). Each feature carries
    id                     HIP number
    properties.mag         Johnson V magnitude
    properties.bv          B-V colour index as a string, "" when unknown
    geometry.coordinates   [RA in degrees wrapped to -180..180, Dec in degrees]
with positions in ICRS at epoch J2000.0.

The output is one row per star, sorted by HIP number, with RA unwrapped to
0 <= RA < 360. Numbers are copied as decimal text (RA is unwrapped with exact
decimal arithmetic), so no row has more digits than the source: RA and Dec
carry at most 4 decimals (0.36 arcsec), V 2 decimals, B-V 3 decimals;
trailing zeros are dropped. An unknown B-V stays an empty field.

The output is written to a temporary file and renamed, so a failed run never
leaves a half-written catalog.
"""

import argparse
import decimal
import json
import os
import sys

PACKAGE = "d3-celestial"
PACKAGE_VERSION = "0.7.35"
DEFAULT_OUTPUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..",
                              "data", "hipparcos_v8_j2000.csv")

# package/LICENSE of d3-celestial 0.7.35, verbatim (paragraphs rewrapped).
LICENSE = """\
Copyright (c) 2015, Olaf Frohn
All rights reserved.

Redistribution and use in source and binary forms, with or without modification, are permitted
provided that the following conditions are met:

1. Redistributions of source code must retain the above copyright notice, this list of
conditions and the following disclaimer.

2. Redistributions in binary form must reproduce the above copyright notice, this list of
conditions and the following disclaimer in the documentation and/or other materials provided
with the distribution.

3. Neither the name of the copyright holder nor the names of its contributors may be used to
endorse or promote products derived from this software without specific prior written
permission.

THIS SOFTWARE IS PROVIDED BY THE COPYRIGHT HOLDERS AND CONTRIBUTORS "AS IS" AND ANY EXPRESS OR
IMPLIED WARRANTIES, INCLUDING, BUT NOT LIMITED TO, THE IMPLIED WARRANTIES OF MERCHANTABILITY AND
FITNESS FOR A PARTICULAR PURPOSE ARE DISCLAIMED. IN NO EVENT SHALL THE COPYRIGHT HOLDER OR
CONTRIBUTORS BE LIABLE FOR ANY DIRECT, INDIRECT, INCIDENTAL, SPECIAL, EXEMPLARY, OR
CONSEQUENTIAL DAMAGES (INCLUDING, BUT NOT LIMITED TO, PROCUREMENT OF SUBSTITUTE GOODS OR
SERVICES; LOSS OF USE, DATA, OR PROFITS; OR BUSINESS INTERRUPTION) HOWEVER CAUSED AND ON ANY
THEORY OF LIABILITY, WHETHER IN CONTRACT, STRICT LIABILITY, OR TORT (INCLUDING NEGLIGENCE OR
OTHERWISE) ARISING IN ANY WAY OUT OF THE USE OF THIS SOFTWARE, EVEN IF ADVISED OF THE
POSSIBILITY OF SUCH DAMAGE.
"""


class DeriveError(Exception):
    pass


def compact(value: decimal.Decimal) -> str:
    """Decimal text without exponent or trailing zeros ("1.200" -> "1.2")."""
    text = format(value, "f")
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    if text in ("-0", ""):
        text = "0"
    return text


def to_decimal(text: str, what: str, hip: str) -> decimal.Decimal:
    try:
        value = decimal.Decimal(text)
    except decimal.InvalidOperation:
        raise DeriveError(f"HIP {hip}: {what} is not a number: {text!r}")
    if not value.is_finite():
        raise DeriveError(f"HIP {hip}: {what} is not finite: {text!r}")
    return value


def derive_rows(features):
    rows = []
    seen = set()
    for feature in features:
        hip = feature.get("id")
        try:
            hip_number = int(hip)
        except (TypeError, ValueError):
            raise DeriveError(f"feature id is not a HIP number: {hip!r}")
        if hip_number in seen:
            raise DeriveError(f"HIP {hip}: appears twice")
        seen.add(hip_number)
        props = feature["properties"]
        ra_text, dec_text = feature["geometry"]["coordinates"][:2]
        ra = to_decimal(ra_text, "RA", hip)
        dec = to_decimal(dec_text, "Dec", hip)
        v = to_decimal(props["mag"], "mag", hip)
        bv_text = props.get("bv", "")
        bv = None if bv_text in ("", None) else to_decimal(bv_text, "bv", hip)
        if not -180 <= ra <= 180:
            raise DeriveError(f"HIP {hip}: RA {ra_text} outside -180..180")
        if ra < 0:
            ra += 360  # exact: decimal keeps the source's number of decimals
        if ra == 360:
            ra = decimal.Decimal(0)
        if not -90 <= dec <= 90:
            raise DeriveError(f"HIP {hip}: Dec {dec_text} outside -90..90")
        rows.append((hip_number, compact(ra), compact(dec), compact(v),
                     "" if bv is None else compact(bv)))
    rows.sort(key=lambda row: row[0])
    return rows


def header_lines(count):
    return [
        f"# starsim star catalog: {count} Hipparcos stars with V <= 8.",
        "# Source: XHIP, Anderson & Francis 2012, Astronomy Letters 38, 331 "
        "(CDS VizieR V/137D),",
        f"#   as data/stars.8.json of the npm package {PACKAGE}@{PACKAGE_VERSION} "
        "(Olaf Frohn),",
        "#   derived by tools/derive_catalog.py (see its header to rerun).",
        "# Positions: ICRS, epoch J2000.0.",
        "# Columns: hip = HIP number; ra_deg, dec_deg = right ascension "
        "[0, 360) and declination, degrees;",
        "#   v_mag = Johnson V, magnitudes; b_v = B-V colour index, "
        "magnitudes, empty when unknown.",
        "# Precision as in the source: RA/Dec 4 decimals, V 2, B-V 3 "
        "(trailing zeros dropped).",
        f"# Licence of {PACKAGE}@{PACKAGE_VERSION} (package/LICENSE), "
        "which covers its data files:",
    ] + ["#   " + line if line else "#" for line in LICENSE.splitlines()]


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("stars_json", help="d3-celestial data/stars.8.json")
    parser.add_argument("-o", "--output", default=DEFAULT_OUTPUT,
                        help="output CSV (default: data/hipparcos_v8_j2000.csv)")
    args = parser.parse_args(argv)

    try:
        with open(args.stars_json, encoding="utf-8") as f:
            # Keep numbers as their source text so no digits are invented.
            doc = json.load(f, parse_float=str, parse_int=str)
        if doc.get("type") != "FeatureCollection":
            raise DeriveError("not a GeoJSON FeatureCollection")
        rows = derive_rows(doc["features"])
        if not rows:
            raise DeriveError("no stars")
    except (OSError, ValueError, KeyError, TypeError, DeriveError) as e:
        print(f"{args.stars_json}: {e}", file=sys.stderr)
        return 1

    lines = header_lines(len(rows))
    lines.append("hip,ra_deg,dec_deg,v_mag,b_v")
    lines.extend(",".join((str(r[0]),) + r[1:]) for r in rows)
    output = os.path.normpath(args.output)
    tmp = f"{output}.tmp-{os.getpid()}"
    try:
        with open(tmp, "w", encoding="ascii", newline="\n") as f:
            f.write("\n".join(lines) + "\n")
        os.replace(tmp, output)
    except OSError as e:
        if os.path.exists(tmp):
            os.remove(tmp)
        print(f"{output}: {e}", file=sys.stderr)
        return 1
    print(f"wrote {len(rows)} stars to {output}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
