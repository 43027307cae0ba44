#!/usr/bin/env bash
# Install creepdem's Debian dependencies (idempotent) and build it in Release.
# Usage: [WITH_LAMMPS=1] scripts/setup.sh [--no-build] [--with-paraview]
#   --with-paraview  also ParaView (paraview, python3-paraview: about 0.8 GB) for the XDMF
#                    reader test, ctest label `paraview` (skipped without it, docs/python.md)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=1
pkgs=(build-essential cmake pkg-config
      libeigen3-dev libnlopt-dev libnlopt-cxx-dev libceres-dev libsundials-dev
      libhdf5-dev libgtest-dev libgmock-dev libbenchmark-dev libtomlplusplus-dev
      libcli11-dev libfmt-dev libspdlog-dev libopenmpi-dev openmpi-bin gnuplot-nox
      python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib clang-format)
for arg in "$@"; do
  case "$arg" in
    --no-build) build=0 ;;
    --with-paraview) pkgs+=(paraview python3-paraview) ;;
    *) echo "setup: unknown option $arg (--no-build, --with-paraview)" >&2; exit 2 ;;
  esac
done
# WITH_LAMMPS=1: also the LAMMPS peer of the benchmarks (scripts/bench.sh, scripts/bench_lammps.sh).
[ -n "${WITH_LAMMPS:-}" ] && pkgs+=(lammps)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
[ "$build" = 1 ] || exit 0
cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$here/build" -j "$(nproc)"
