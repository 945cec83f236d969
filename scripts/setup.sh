#!/usr/bin/env bash
# Installs the Debian packages that the build, the tests and the benchmarks
# need. Idempotent: installs only what is missing, and runs apt-get update
# only then. Run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake pkg-config   # toolchain
  libhwloc-dev hwloc                 # topology and pinning
  libcmocka-dev                      # tests
  libbenchmark-dev g++               # benchmarks (Google Benchmark, C++ wrapper)
  gfortran                           # the Fortran module's example and tests
  libgsl-dev                         # benchmark baselines only
  libglpk-dev                        # the global L1 baseline (LP solver)
  libxml2-utils                      # xmllint validates the SVG output in tests
  python3                            # test data generators in scripts
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
