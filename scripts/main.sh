#!/usr/bin/env bash
# Sets up, builds and runs the main job: the paper's design study, written into results/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/build.sh" --target halfcar
cd "$root"
./build/src/halfcar run studies/seed_paper.json --out results/seed_paper
