#!/usr/bin/env bash
# Installs the build and test dependencies of tightfit (Debian/Ubuntu).  Idempotent: when every
# package is already installed it does nothing -- no apt-get update, no root needed.
set -euo pipefail

packages=(
  build-essential cmake g++
  nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  libglpk-dev libgmp-dev libqhull-dev libompl-dev libfcl-dev libassimp-dev libpolyclipping-dev
  python3 python3-shapely python3-numpy
  clang-14 libclang-rt-14-dev
  # OMPL's benchmark log reader (ompl_benchmark_statistics, the OMPL log test) and the README's plot of its database
  ompl-demos python3-matplotlib sqlite3
  # The Python module (python/) and its tests: pybind11, Python's headers, pytest, Dask distributed.
  pybind11-dev python3-dev python3-pytest python3-distributed
  pkg-config  # the consumer test builds against the installed tightfit.pc (tests/consumer)
  # Pictures: --png rasterizes the SVG with librsvg onto cairo; the player test runs headless chromium
  # and decodes its screenshots with cairo (docs/pictures.md).
  librsvg2-dev libcairo2-dev chromium
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  if [[ "$status" != "install ok installed" ]]; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages are installed"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo=()
if [[ $(id -u) -ne 0 ]]; then
  if ! command -v sudo >/dev/null 2>&1; then
    echo "install-deps: not root and no sudo; install these packages: ${missing[*]}" >&2
    exit 1
  fi
  sudo=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update
"${sudo[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
