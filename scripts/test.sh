#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite:
#   1. build/           Release, warnings as errors, every optional component required
#                       (HALFCAR_REQUIRE_ALL: a missing one fails the configuration, a test
#                       that would skip fails): every test (C++, Python, MPI, scripts,
#                       schema, install);
#   2. build-sanitize/  (HALFCAR_SANITIZE_TESTS=1 only) Debug (-O1) with AddressSanitizer +
#                       UndefinedBehaviorSanitizer: every test but those labelled `long`.
#                       Not on by default: the pass takes about 45 minutes on 2 cores.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="$(nproc)"
"$root/scripts/setup.sh"

cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release -DHALFCAR_WERROR=ON \
      -DHALFCAR_REQUIRE_ALL=ON >/dev/null
cmake --build "$root/build" --parallel "$jobs"
(cd "$root/build" && ctest --output-on-failure --parallel "$jobs" --timeout 1200)

if [ "${HALFCAR_SANITIZE_TESTS:-0}" != 0 ]; then
  cmake -S "$root" -B "$root/build-sanitize" -DCMAKE_BUILD_TYPE=Debug \
        "-DCMAKE_CXX_FLAGS_DEBUG=-g -O1" -DHALFCAR_SANITIZE=ON -DHALFCAR_WERROR=OFF \
        -DHALFCAR_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build "$root/build-sanitize" --parallel "$jobs"
  (cd "$root/build-sanitize" &&
   ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
   ctest --output-on-failure --parallel "$jobs" --timeout 1200 --label-exclude long)
fi
