#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs the Debian 12 packages Pencilvox needs to build, test, benchmark
# (python3-matplotlib: scripts/bench-scaling.py's plot; python3-skimage: CIEDE2000
# in scripts/colour-chart.py) and render.
# Run as root (or with sudo). Safe to run again: apt-get skips what is there.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
  build-essential cmake ninja-build ccache pkg-config git clang libclang-rt-14-dev \
  libopenvdb-dev libboost-iostreams-dev libtbb-dev libblosc-dev \
  pybind11-dev python3-dev \
  libopenimageio-dev openimageio-tools python3-openimageio \
  python3-openvdb python3-numpy python3-pytest python3-scipy python3-matplotlib python3-skimage \
  nlohmann-json3-dev libcli11-dev libfmt-dev \
  libgtest-dev libgmock-dev googletest libbenchmark-dev \
  blender xvfb xauth zip python3-venv
