#!/usr/bin/env bash
# Installs the Debian packages hopper needs (only the missing ones), then configures and
# builds a Release tree in build/. Idempotent: quiet when everything is present.
# Usage: scripts/setup.sh            (packages + build)
#        SKIP_BUILD=1 scripts/setup.sh (packages only)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake ninja-build pkg-config
          libeigen3-dev libboost-dev libboost-math-dev libmpfr-dev
          libnlopt-cxx-dev libnlopt-dev libpagmo-dev libtbb-dev
          libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev
          libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox clang-format git ccache
          pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib python3-tqdm
          python3-xarray python3-netcdf4
          python3-venv python3-pip python3-setuptools python3-wheel
          python3-nbclient python3-nbformat python3-ipykernel
          openmpi-bin libopenmpi-dev
          slurm-wlm munge)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

if [ "${SKIP_BUILD:-0}" != "1" ]; then
  mkdir -p build
  # The Python module is built for Debian's interpreter (it has python3-numpy); the python3
  # first on PATH may be another one.
  if ! cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3 \
      >build/configure.log 2>&1; then
    tail -n 30 build/configure.log >&2; echo "setup: configure failed (build/configure.log)" >&2; exit 1
  fi
  echo "setup: building (Release, $(nproc) jobs)..." >&2
  if ! cmake --build build -j "$(nproc)" >build/build.log 2>&1; then
    grep -E "error|Error" build/build.log | head -n 30 >&2
    echo "setup: build failed (build/build.log)" >&2; exit 1
  fi
fi
