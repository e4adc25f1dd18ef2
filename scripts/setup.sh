#!/usr/bin/env bash
# Installs every build, test and plotting dependency of halfcar from Debian packages (the
# Python module's too: pybind11 and the packages its tests and examples import).
# Safe to run any number of times: it does nothing when all packages are present.
set -euo pipefail

packages=(
  build-essential cmake pkg-config gfortran
  libeigen3-dev libboost-dev nlohmann-json3-dev libcli11-dev
  liblapack-dev libblas-dev libslicot-dev libfftw3-dev
  coinor-libipopt-dev libnlopt-cxx-dev libceres-dev libpagmo-dev
  libsqlite3-dev libxxhash-dev gnuplot-nox
  libopenmpi-dev openmpi-bin
  libgtest-dev libgmock-dev libbenchmark-dev valgrind clang-format
  python3-jsonschema
  python3-dev pybind11-dev
  python3-numpy python3-pandas python3-pytest python3-scipy python3-matplotlib python3-distributed
  jupyter-nbconvert python3-ipykernel
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "setup: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
