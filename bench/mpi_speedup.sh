#!/usr/bin/env bash
# Speedup of `halfcar run` and `halfcar simulate` on 2 MPI ranks over 1 process, one thread
# per rank (docs/parallel.md):
#   sweep:    a grid of 80 speeds x 50 preview distances (4000 designs), fresh store each run;
#   simulate: the seed vehicle, 200 realizations of 100 s.
# Each configuration runs REPEATS times (interleaved); the medians of the whole command's
# wall time and of the run's own wall_time (summary.json / the simulate document, which leaves
# out mpirun's start-up) give the speedup and the efficiency (speedup / ranks).
# Usage: bench/mpi_speedup.sh [HALFCAR_BINARY] [REPEATS]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
halfcar="${1:-$root/build/src/halfcar}"
repeats="${2:-5}"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpirun=(mpirun --oversubscribe)
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT

python3 - "$root" "$scratch" <<'PY'
import json, sys
root, scratch = sys.argv[1], sys.argv[2]
seed = json.load(open(f"{root}/studies/seed_vehicle.json"))
sweep = dict(seed, name="bench_sweep", study={
    "kind": "sweep", "threads": 1,
    "variables": [{"path": "/road/speed", "values": [5 + 25 * i / 79 for i in range(80)]},
                  {"path": "/control/preview_distance", "values": [0.1 * i for i in range(50)]}]})
json.dump(sweep, open(f"{scratch}/sweep.json", "w"))
simulate = dict(seed, monte_carlo={"realizations": 200, "duration": 100, "seed": 1, "threads": 1})
json.dump(simulate, open(f"{scratch}/simulate.json", "w"))
PY

now() { date +%s.%N; }
# run KIND RANKS I: one timed run; prints "command_seconds run_seconds"
run() {
  local kind=$1 ranks=$2 i=$3 launcher=()
  [ "$ranks" -gt 1 ] && launcher=("${mpirun[@]}" -n "$ranks")
  local out="$scratch/$kind.$ranks.$i" start end
  start=$(now)
  if [ "$kind" = sweep ]; then
    "${launcher[@]}" "$halfcar" run "$scratch/sweep.json" -o "$out" --quiet --no-plots \
        --threads-per-rank 1 >/dev/null
    end=$(now)
    inner=$(python3 -c "import json; print(json.load(open('$out/summary.json'))['wall_time'])")
  else
    "${launcher[@]}" "$halfcar" simulate "$scratch/simulate.json" --quiet --threads-per-rank 1 \
        -o "$out.json"
    end=$(now)
    inner=$(python3 -c "import json; print(json.load(open('$out.json'))['monte_carlo']['wall_time'])")
  fi
  echo "$(python3 -c "print($end - $start)") $inner"
}

for kind in sweep simulate; do
  : >"$scratch/$kind.times"
  for i in $(seq "$repeats"); do
    for ranks in 1 2; do
      echo "$ranks $(run "$kind" "$ranks" "$i")" >>"$scratch/$kind.times"
    done
  done
  # The results do not depend on the rank count.
  if [ "$kind" = sweep ]; then
    python3 "$root/scripts/compare_results.py" "$scratch/sweep.1.1" "$scratch/sweep.2.1" >/dev/null
  else
    mkdir -p "$scratch/s1" "$scratch/s2"
    cp "$scratch/simulate.1.1.json" "$scratch/s1/out.json"
    cp "$scratch/simulate.2.1.json" "$scratch/s2/out.json"
    python3 "$root/scripts/compare_results.py" "$scratch/s1" "$scratch/s2" >/dev/null
  fi
  python3 - "$kind" "$scratch/$kind.times" <<'PY'
import statistics, sys
kind, rows = sys.argv[1], [line.split() for line in open(sys.argv[2])]
med = lambda ranks, col: statistics.median(float(r[col]) for r in rows if r[0] == ranks)
for col, what in ((1, "command"), (2, "run")):
    one, two = med("1", col), med("2", col)
    s = one / two
    print(f"{kind:8s} {what:7s} wall: 1 rank {one:7.3f} s, 2 ranks {two:7.3f} s, "
          f"speedup {s:.2f}, efficiency {s / 2:.0%} (medians of {len(rows) // 2})")
PY
done
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores"
