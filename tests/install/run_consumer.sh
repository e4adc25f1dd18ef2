#!/usr/bin/env bash
# Installs the build tree into a scratch prefix, then configures, builds and runs the
# consumer project against it with find_package(halfcar). Usage: run_consumer.sh BUILD_DIR
set -euo pipefail
build="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
cmake -S "$here/consumer" -B "$scratch/build" -DCMAKE_PREFIX_PATH="$scratch/prefix" \
      -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$scratch/build" >/dev/null
# The solver core's link line: no JSON, SQLite, CLI11, optimizer or Ceres library in it.
link="$(cat "$scratch/build/CMakeFiles/consumer.dir/link.txt")"
echo "link: $link"
for forbidden in nlohmann json sqlite CLI11 ipopt nlopt pagmo ceres; do
  if grep -qi -- "$forbidden" <<<"$link"; then
    echo "the solver core links $forbidden" >&2
    exit 1
  fi
done
"$scratch/build/consumer"
