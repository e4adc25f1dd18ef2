#!/usr/bin/env bash
# The installed package as a C++ user meets it, with HALFCAR_PLUGIN_DIR unset throughout
# except where it is the remedy tried:
#   1. installs the build tree under a scratch prefix the build was not configured with;
#   2. builds the C++ guide's examples (examples/cpp, docs/cpp.md) and the CAREX consumer
#      (tests/install/consumer, which also compiles every installed header) against it with
#      find_package(halfcar), checks that no internal header was installed and the examples'
#      link lines, and runs them: lqr and CAREX's Schur solves load the SLICOT plugin, which
#      must be the scratch prefix's;
#   3. moves the installed tree: the installed executable finds its plugins relative to
#      itself (a fit loads the Ceres plugin), the CAREX consumer configured afresh finds the
#      new place, and the one built before the move says where it looked and runs with
#      HALFCAR_PLUGIN_DIR.
# Usage: run_consumer.sh BUILD_DIR SOURCE_DIR CONFIGURED_PREFIX
set -euo pipefail
build="$1"
source="$2"
configured_prefix="$3"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
unset HALFCAR_PLUGIN_DIR
fail() {
  echo "$*" >&2
  exit 1
}
# Warnings are errors here, as in halfcar's own build (with its exception for GCC 12's
# spurious -Wrestrict in std::string, cmake/HalfcarModule.cmake): the examples, the CAREX
# consumer and the source the package config generates compile cleanly.
configure() {  # PROJECT PREFIX BUILD_DIR [CMAKE_ARGUMENTS...]
  cmake -S "$1" -B "$3" -DCMAKE_PREFIX_PATH="$2" -DCMAKE_BUILD_TYPE=Release \
        "-DCMAKE_CXX_FLAGS=-Wall -Wextra -Werror -Wno-restrict" "${@:4}" >/dev/null
}
# The SLICOT plugin the consumer's CAREX run loaded must be under PREFIX.
expect_plugin_under() {  # OUTPUT PREFIX
  grep -q "^plugin $2/lib/halfcar/halfcar_slicot.so\$" "$1" ||
    fail "the SLICOT plugin was not loaded from $2: $(grep '^plugin' "$1")"
}

cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
# The installed headers are the API: the plugins' interfaces and the optimizer backends are
# not among them (the consumer project compiles every header that is).
for internal in control/slicot.h control/slicot_plugin_abi.h optimization/optimizer_backend.h \
                optimization/evaluation_tracker.h optimization/ipopt_plugin_abi.h \
                fitting/fit_plugin_abi.h fitting/loop_residual.h distributed/cluster_backend.h; do
  [ ! -e "$scratch/prefix/include/halfcar/$internal" ] || fail "internal header installed: $internal"
done
[ -e "$scratch/prefix/include/halfcar/solver/design_evaluation.h" ] || fail "no solver/design_evaluation.h"
configure "$source/examples/cpp" "$scratch/prefix" "$scratch/examples"
configure "$here/consumer" "$scratch/prefix" "$scratch/carex" -DHALFCAR_SOURCE_DIR="$source"
cmake --build "$scratch/examples" --parallel 2 >/dev/null
cmake --build "$scratch/carex" --parallel 2 >/dev/null

# The solver core's and the Riccati routes' link lines: no JSON, SQLite, CLI11, optimizer,
# Ceres or SLICOT library in them (SLICOT comes as the plugin).
for target in evaluate_design design_sensitivities lqr; do
  link="$(cat "$scratch/examples/CMakeFiles/$target.dir/link.txt")"
  for forbidden in nlohmann json sqlite CLI11 ipopt nlopt pagmo ceres slicot; do
    if grep -qi -- "$forbidden" <<<"$link"; then
      fail "$target links $forbidden: $link"
    fi
  done
done

# The seed vehicle's front tyre-deflection rms against the whole-chain reference figure of
# docs/method.md §6 (4.2210 mm, computed independently).
"$scratch/examples/evaluate_design" | tee "$scratch/evaluate.txt"
tyre="$(sed -n 's/^front tyre deflection rms \([^ ]*\) m.*/\1/p' "$scratch/evaluate.txt")"
awk -v t="$tyre" 'BEGIN { d = t - 4.2210e-3; exit !(d <= 0.5e-7 && d >= -0.5e-7) }' ||
  fail "front tyre deflection rms $tyre m, expected 4.2210e-3 m"
"$scratch/examples/design_sensitivities"
"$scratch/examples/lqr"
"$scratch/carex/carex_schur" | tee "$scratch/carex.txt"
grep -q "^CareBySchur solved 15 of 15 CAREX examples$" "$scratch/carex.txt" ||
  fail "the installed CareBySchur did not solve every CAREX example"
expect_plugin_under "$scratch/carex.txt" "$scratch/prefix"

# Relocated.
mv "$scratch/prefix" "$scratch/moved"
"$scratch/moved/bin/halfcar" fit "$source/studies/fit_example.json" --no-plots \
  -o "$scratch/fit" >/dev/null
# Its report inlines the charting library the tree carries (share/halfcar/report).
grep -q "vega-lite 5" "$scratch/report.html" ||
  fail "the moved executable's fit report lacks the charting library"
configure "$here/consumer" "$scratch/moved" "$scratch/carex-moved" -DHALFCAR_SOURCE_DIR="$source"
cmake --build "$scratch/carex-moved" --parallel 2 >/dev/null
"$scratch/carex-moved/carex_schur" >"$scratch/carex-moved.txt"
expect_plugin_under "$scratch/carex-moved.txt" "$scratch/moved"
# Built before the move, the consumer looks where the tree was (and in the configured prefix,
# which must not hold plugins for this check to say anything).
if [ ! -e "$configured_prefix/lib/halfcar/halfcar_slicot.so" ]; then
  status=0
  "$scratch/carex/carex_schur" >/dev/null 2>"$scratch/stale.txt" || status=$?
  [ "$status" = 4 ] || fail "the consumer built before the move exited $status, expected 4"
  grep -q "$scratch/prefix/lib/halfcar/halfcar_slicot.so" "$scratch/stale.txt" &&
    grep -q "set HALFCAR_PLUGIN_DIR to its directory" "$scratch/stale.txt" ||
    fail "unexpected message: $(cat "$scratch/stale.txt")"
  echo "built before the move: $(cat "$scratch/stale.txt")"
fi
HALFCAR_PLUGIN_DIR="$scratch/moved/lib/halfcar" "$scratch/carex/carex_schur" \
  >"$scratch/carex-override.txt"
expect_plugin_under "$scratch/carex-override.txt" "$scratch/moved"
echo "installed under $scratch/prefix, moved to $scratch/moved: plugins found in both"
