#!/usr/bin/env bash
# Installs the Debian (12, bookworm) packages neuroshard needs to build, test and benchmark.
# Installing needs root: run as root, or as a user with sudo, which the script then asks for.
set -euo pipefail

if [[ ${EUID} -ne 0 ]]; then
  if ! command -v sudo >/dev/null; then
    echo "install-deps.sh: installing packages needs root, and sudo is not installed; run it as root" >&2
    exit 1
  fi
  exec sudo "$0" "$@"
fi

packages=(
  # toolchain and build
  build-essential cmake ninja-build pkg-config
  # libraries
  libeigen3-dev libboost-dev libspdlog-dev libfmt-dev libopencv-dev nlohmann-json3-dev
  libcli11-dev libtomlplusplus-dev libxtensor-dev
  # NIR graph files (HDF5), and NIR's own reader for the tests that check them
  libhdf5-dev python3-h5py
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # fixture scripts and the Brian2 comparison
  python3 python3-numpy python3-opencv python3-brian
  # the Python module and its tests
  python3-dev pybind11-dev python3-pybind11 python3-pytest
  # fuzzing: clang with libFuzzer
  clang libclang-rt-14-dev
  # multi-process runs
  openmpi-bin libopenmpi-dev
)

export DEBIAN_FRONTEND=noninteractive
apt-get update
apt-get install -y --no-install-recommends "${packages[@]}"
