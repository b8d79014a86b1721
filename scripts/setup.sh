#!/usr/bin/env bash
# Installs the Debian 12 packages flexmbd needs (only those missing), then configures and builds
# a Release tree in build/. Safe to run again: apt is skipped when everything is there, and the
# build is incremental (ccache keeps object files across fresh clones).
# Optional: FLEXMBD_BENCHMARK_PACKAGES=1 also installs the packages only some benchmarks need
# (benchmark_packages below: CalculiX's ccx for benchmarks/calculix_three_bar.py, SciPy for
# benchmarks/three_bar_deflection_bands.py, mpi4py for benchmarks/mpi_latency.py); without it
# the set-up is unchanged.
# Usage: scripts/setup.sh [TARGET]: builds only TARGET (default: all, every test included);
# scripts/run_benchmark.sh asks for `flexmbd`, the executable, so a fresh machine reaches the
# main job before the tests are compiled.
set -euo pipefail
target="${1:-all}"
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

# The study (scripts/run_study.sh) renders its report with python3-markdown and its stress-wave
# frames with ParaView's pvbatch, which on Debian 12 needs an X display (xvfb-run, xauth); python3-pil
# writes the animated GIF. CI's study tests need them, so they are in the base list.
# openmpi-bin: mpiexec, which the tests unit/mpi_* run on 2 ranks. clang-format (version 14 on
# Debian 12): the test `format` and scripts/format.sh.
packages=(libdeal.ii-dev gmsh cmake g++ make ccache python3-matplotlib python3-numpy libopenblas0-pthread
  python3-markdown python3-pil paraview python3-paraview xvfb xauth openmpi-bin clang-format)
benchmark_packages=(calculix-ccx python3-scipy python3-mpi4py)
if [ "${FLEXMBD_BENCHMARK_PACKAGES:-0}" = 1 ]; then
  packages+=("${benchmark_packages[@]}")
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "flexmbd setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y --no-install-recommends "${missing[@]}"
fi

# ccache: hits across clone paths need these (see doc/building.md).
export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/flexmbd-ccache}"
export CCACHE_NOHASHDIR=true
export CCACHE_BASEDIR="$(dirname "$root")"
export CCACHE_MAXSIZE=2G

jobs="${FLEXMBD_JOBS:-$(nproc)}"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER_LAUNCHER=ccache >/dev/null
cmake --build "$root/build" -j "$jobs" --target "$target"
