#!/usr/bin/env bash
# Installs every build, test and plotting dependency of halfcar from Debian packages (the
# Python module's too: pybind11 and the packages its tests and examples import), clang with
# its libFuzzer and sanitizer runtimes for the fuzz pass of scripts/test.sh, Node.js and
# Chromium for the study reports' browser test, and the npm packages of package-lock.json (the
# charting library the reports inline, puppeteer-core). Safe to run any number of times: it
# does nothing when all packages are present.
set -euo pipefail

packages=(
  build-essential cmake pkg-config gfortran
  libeigen3-dev libboost-dev nlohmann-json3-dev libcli11-dev
  liblapack-dev libblas-dev libslicot-dev libfftw3-dev
  coinor-libipopt-dev libnlopt-cxx-dev libceres-dev libpagmo-dev
  libsqlite3-dev libxxhash-dev gnuplot-nox
  libopenmpi-dev openmpi-bin
  libgtest-dev libgmock-dev libbenchmark-dev valgrind clang-format
  clang libclang-rt-14-dev
  python3-jsonschema
  python3-dev pybind11-dev
  python3-numpy python3-pandas python3-pytest python3-scipy python3-matplotlib python3-distributed
  jupyter-nbconvert python3-ipykernel
  chromium
)
# Node.js and npm: Debian's, unless a Node.js that carries its own npm is installed already.
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The npm packages, exactly as package-lock.json pins them, once per change of the lock file.
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if ! cmp -s "$root/package-lock.json" "$root/node_modules/.halfcar-package-lock.json"; then
  echo "setup: npm ci (package-lock.json)" >&2
  (cd "$root" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
  cp "$root/package-lock.json" "$root/node_modules/.halfcar-package-lock.json"
fi
