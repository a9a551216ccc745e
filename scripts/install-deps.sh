#!/usr/bin/env bash
# Installs every build and run dependency of drumdem from Debian 12 packages.
# Used by both README commands and by .ci/run, so there is one list to keep true.
set -euo pipefail

packages=(
  build-essential cmake git
  ninja-build          # the generator of every preset (scripts/configure.sh)
  libsundials-dev      # CVODE / ARKODE references (6.4)
  libgsl-dev           # least-squares fits
  libeigen3-dev        # small dense linear algebra
  libboost-test-dev    # unit tests
  libtoml11-dev        # scene files
  libcli11-dev         # command line
  libbenchmark-dev     # throughput benchmarks
  nlohmann-json3-dev   # run manifests, verification reports
  gnuplot-nox          # figures (pngcairo terminal)
  libopenmpi-dev openmpi-bin   # distributed studies (optional at build time; tested in CI)
  clang libclang-rt-14-dev     # libFuzzer targets (scripts/fuzz.sh), the sanitizer build (scripts/sanitize.sh: clang++)
  libomp-dev                   # OpenMP for clang++ (the sanitizer and fuzz builds); g++ brings its own libgomp
  clang-format                 # clang-format 14: scripts/format.sh, the format check in CI
  jq                           # scripts/fingerprint.sh
  python3-vtk9                 # an independent reader of the binary .vtp frames (tests/vtk_reads_frame.py)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
