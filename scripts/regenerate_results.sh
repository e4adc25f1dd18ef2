#!/usr/bin/env bash
# Reruns every shipped study into its committed folder under results/ (and the example fit),
# from a fresh store each time, with the build in build/ (scripts/build.sh makes it).
# scripts/compare_results.py OLD NEW shows what moved; commit the folders with the change
# that moved them.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
halfcar="$root/build/src/halfcar"
cd "$root"
for dir in results/*/; do
  name="$(basename "$dir")"
  [ -f "studies/$name.json" ] || continue
  if [ "$name" = fit_example ]; then
    "$halfcar" fit "studies/$name.json" -o "results/$name/fit.json"
  else
    rm -f "results/$name"/evaluations.sqlite*
    "$halfcar" run "studies/$name.json" --out "results/$name"
    rm -f "results/$name"/evaluations.sqlite* "results/$name/.halfcar.lock"
  fi
done
