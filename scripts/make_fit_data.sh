#!/usr/bin/env bash
# Makes the example loops in data/fit/ with the project's own Bouc–Wen simulator
# (src/fitting/synthetic_loops.h): one spring, three test-rig records at different
# amplitudes and frequencies, 1 % force noise, fixed seeds. The stated parameters are
#   stiffness 20000 N/m, alpha 0.6, damping 800 N s/m, A 1, beta 700 m^-1.5,
#   gamma 2100 m^-1.5, n 1.5, force offset 15 N
# (saturation displacement (A/(beta+gamma))^(1/n) = 5 mm). Then fit them with
#   halfcar fit studies/fit_example.json -o results/fit_example/fit.json
# Usage: scripts/make_fit_data.sh [BUILD_DIR]   (default: build/, built if needed)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
if [ ! -x "$build/src/fitting/halfcar_make_loops" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" --target halfcar_make_loops >/dev/null
fi
make_loops="$build/src/fitting/halfcar_make_loops"
spring=(--stiffness 20000 --alpha 0.6 --damping 800 --A 1 --beta 700 --gamma 2100 --n 1.5
        --force-offset 15 --force-noise 0.01 --samples 2000)
"$make_loops" "${spring[@]}" --amplitude 0.005 --frequency 0.5 --cycles 3 --seed 101 \
  -o "$root/data/fit/loop_5mm_0.5Hz.csv"
"$make_loops" "${spring[@]}" --amplitude 0.010 --frequency 1.0 --cycles 3 --seed 102 \
  -o "$root/data/fit/loop_10mm_1Hz.csv"
"$make_loops" "${spring[@]}" --amplitude 0.020 --frequency 2.0 --cycles 3 --seed 103 \
  -o "$root/data/fit/loop_20mm_2Hz.csv"
echo "wrote data/fit/loop_5mm_0.5Hz.csv data/fit/loop_10mm_1Hz.csv data/fit/loop_20mm_2Hz.csv"
