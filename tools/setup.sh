#!/usr/bin/env bash
# Installs every Debian 12 package thermodem needs to build, test, benchmark and plot.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
    build-essential cmake ninja-build git pkg-config \
    libeigen3-dev libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev \
    libgmsh-dev gmsh libomp-dev libhdf5-dev libcgal-dev voro++-dev libnlopt-cxx-dev zlib1g-dev \
    libgtest-dev libgmock-dev libbenchmark-dev \
    python3 python3-dev python3-numpy python3-matplotlib python3-pytest python3-pandas pybind11-dev \
    python3-mpi4py openmpi-bin python3-distributed \
    clang clang-format >/dev/null
echo "setup: packages installed"
