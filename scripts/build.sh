#!/usr/bin/env bash
# Configures and builds halfcar (Release) into build/. Used by main.sh and test.sh.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
# Configured once (3 s of every run otherwise): the build itself re-runs CMake whenever a
# CMakeLists.txt or other CMake input has changed.
if ! grep -qx 'CMAKE_BUILD_TYPE:STRING=Release' "$root/build/CMakeCache.txt" 2>/dev/null; then
  cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$root/build" --parallel "$(nproc)" "$@"
