#!/usr/bin/env bash
# Installs every package starsim needs to build, test and be judged by its
# peer tools, from Debian 12's archive. Run as root or with sudo available.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
PACKAGES=(
  # toolchain
  build-essential cmake pkg-config git ca-certificates
  # libraries (docs/design.md required stack + the ones that serve)
  libeigen3-dev libopenexr-dev libembree-dev libceres-dev libgtest-dev libgmock-dev
  libcfitsio-dev libpng-dev libyaml-cpp-dev nlohmann-json3-dev librandom123-dev
  libcli11-dev libbenchmark-dev libfftw3-dev
  # time scales and apparent places (sim/observation.h, sim/apparent_place.h): IAU SOFA as ERFA
  liberfa-dev
  # PNG plots (PTC curves, S-curves, PSF maps): PLplot through its cairo driver, with a font
  libplplot-dev plplot-driver-cairo fonts-dejavu-core
  # peer tools for the end-to-end tests
  astrometry.net astrometry-data-tycho2-10-19 source-extractor python3 python3-astropy python3-numpy
)
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${PACKAGES[@]}"
