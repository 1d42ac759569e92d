#!/usr/bin/env bash
# Installs the Debian (12, bookworm) packages neuroshard needs to build, test and benchmark.
# Run as root: sudo scripts/install-deps.sh
set -euo pipefail

if [[ ${EUID} -ne 0 ]]; then
  echo "install-deps.sh: must run as root (sudo scripts/install-deps.sh)" >&2
  exit 1
fi

packages=(
  # toolchain and build
  build-essential cmake ninja-build pkg-config
  # libraries
  libeigen3-dev libboost-dev libspdlog-dev libfmt-dev libopencv-dev nlohmann-json3-dev
  libcli11-dev libtomlplusplus-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # fixture scripts and the Brian2 comparison
  python3 python3-numpy python3-opencv python3-brian
  # fuzzing: clang with libFuzzer
  clang libclang-rt-14-dev
  # multi-process runs
  openmpi-bin libopenmpi-dev
)

export DEBIAN_FRONTEND=noninteractive
apt-get update
apt-get install -y --no-install-recommends "${packages[@]}"
