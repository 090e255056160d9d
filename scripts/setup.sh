#!/usr/bin/env bash
# Installs the Debian packages ciscal needs (skipping those already present),
# then configures and builds into build/ (or $CISCAL_BUILD_DIR).
#   scripts/setup.sh [TARGET...] [-DCMAKE_OPTION=...]
# Arguments starting with - go to the CMake configure step; the others name
# the targets to build. With targets (e.g. `scripts/setup.sh pa1_app`) only
# the build's packages are installed and only those targets and the
# libraries they need are built, tests and benchmarks left out; without,
# everything is, with what the tests need.
set -euo pipefail
cd "$(dirname "$0")/.."

cmake_args=()
targets=()
for arg in "$@"; do
  case "$arg" in
    -*) cmake_args+=("$arg") ;;
    *) targets+=(--target "$arg") ;;
  esac
done

packages=(cmake g++ make libeigen3-dev libceres-dev libgflags-dev
          libgoogle-glog-dev)
if ((${#targets[@]})); then
  cmake_args=(-DCISCAL_BUILD_TESTS=OFF -DCISCAL_BUILD_BENCH=OFF "${cmake_args[@]}")
else
  # The tests, benchmarks, live streaming and their checks.
  packages+=(libgtest-dev libbenchmark-dev gnuplot-nox libopenigtlink-dev
             python3 python3-dev pybind11-dev python3-pybind11 python3-numpy
             python3-pytest python3-matplotlib chromium)
  cmake_args=(-DCISCAL_BUILD_TESTS=ON -DCISCAL_BUILD_BENCH=ON "${cmake_args[@]}")
fi
# The fuzz targets (fuzz/run.sh) need clang and its libFuzzer runtime.
if [ "${CISCAL_FUZZ:-0}" = 1 ]; then
  packages+=(clang-14 libclang-rt-14-dev)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" \
    || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq "${missing[@]}" >/dev/null
fi

build_dir=${CISCAL_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "${cmake_args[@]}" >/dev/null
cmake --build "$build_dir" -j "$(nproc)" "${targets[@]}"
