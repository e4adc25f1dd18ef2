#!/usr/bin/python3
"""C++ speed against the plain Python references of bench/reference/, measured in one session.

(a) evaluate: BM_EvaluateSeedVehicle/0 of bench/evaluate_bench (SolveEquivalentLinearization of
    studies/seed_vehicle.json, Anderson) against scipy_evaluate.evaluate(spec) (plain SciPy,
    plain fixed-point iteration to the same tolerance), wall time per call.
(b) Monte Carlo: BM_MonteCarlo8x100sOneThread of bench/simulate_bench (the whole run on one
    thread: road and feedforward sampling, RK4 at 1 ms, pooling; seed vehicle, P_d = 2 m,
    default road; it also accumulates the ride measures) against numpy_rk4_monte_carlo
    (16 realizations x 10 s as rows of one NumPy array), simulated seconds per wall second on
    one core. The equivalent-linear solve is outside both clocks.

Each round runs the C++ figure, then the reference, so both see the same machine load; the
table gives the medians over rounds and the ratio (how many times faster the C++ is).

Usage: /usr/bin/python3 bench/reference_speed.py [--rounds 5] [--build build]
           [--only evaluate|monte_carlo]
"""
import os

# One core for the references, as the C++ benchmarks run.
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bench" / "reference"))
import numpy_rk4_monte_carlo  # noqa: E402
import scipy_evaluate  # noqa: E402


def google_benchmark(binary, name, repetitions, min_time):
    """Iteration runs of one benchmark from Google Benchmark's JSON output."""
    out = subprocess.run(
        [str(binary), f"--benchmark_filter=^{name}$", f"--benchmark_repetitions={repetitions}",
         f"--benchmark_min_time={min_time}", "--benchmark_format=json"],
        capture_output=True, text=True, check=True).stdout
    runs = [b for b in json.loads(out)["benchmarks"] if b.get("run_type") == "iteration"]
    if not runs:
        raise RuntimeError(f"{binary}: no runs of {name}")
    return runs


def cxx_evaluate_us(build):
    runs = google_benchmark(build / "bench" / "evaluate_bench", "BM_EvaluateSeedVehicle/0", 5, 0.3)
    factor = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[runs[0]["time_unit"]]
    return statistics.median(b["real_time"] * factor for b in runs)


def reference_evaluate_us(spec, calls=30):
    times = []
    for _ in range(calls):
        start = time.perf_counter()
        scipy_evaluate.evaluate(spec)
        times.append((time.perf_counter() - start) * 1e6)
    return statistics.median(times)


def cxx_monte_carlo_rate(build):
    # UseRealTime() appends "/real_time" to the registered name.
    runs = google_benchmark(build / "bench" / "simulate_bench",
                            "BM_MonteCarlo8x100sOneThread/real_time", 3, 0.5)
    return statistics.median(b["sim_s_per_s"] for b in runs)


def reference_monte_carlo_rate(result, settings, seed):
    rng = np.random.default_rng(seed)
    start = time.perf_counter()
    numpy_rk4_monte_carlo.simulate(result, settings, rng)
    wall = time.perf_counter() - start
    return settings["realizations"] * settings["duration"] / wall


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--build", default=str(ROOT / "build"), help="CMake build directory")
    parser.add_argument("--only", choices=("evaluate", "monte_carlo"))
    args = parser.parse_args()
    build = pathlib.Path(args.build).resolve()
    spec = json.loads((ROOT / "studies" / "seed_vehicle.json").read_text())
    result = scipy_evaluate.evaluate(spec)  # warm-up, and the controller of the simulation
    mc_settings = numpy_rk4_monte_carlo.monte_carlo_settings(
        spec, realizations=16, duration=10.0, transient=1.0)

    rows = []
    if args.only in (None, "evaluate"):
        cxx, ref = [], []
        for _ in range(args.rounds):
            cxx.append(cxx_evaluate_us(build))
            ref.append(reference_evaluate_us(spec))
        c, r = statistics.median(cxx), statistics.median(ref)
        rows.append(("evaluate seed vehicle [us per call]", c, r, r / c, cxx, ref))
    if args.only in (None, "monte_carlo"):
        cxx, ref = [], []
        for i in range(args.rounds):
            cxx.append(cxx_monte_carlo_rate(build))
            ref.append(reference_monte_carlo_rate(result, mc_settings, seed=i + 1))
        c, r = statistics.median(cxx), statistics.median(ref)
        rows.append(("Monte Carlo [simulated s per wall s, 1 core]", c, r, c / r, cxx, ref))

    print(f"medians over {args.rounds} rounds, C++ and reference alternating; "
          "ratio = how many times faster the C++ is")
    print(f"{'figure':46s} {'C++':>10s} {'reference':>10s} {'ratio':>8s}")
    for name, c, r, ratio, _, _ in rows:
        print(f"{name:46s} {c:10.1f} {r:10.1f} {ratio:8.1f}")
    for name, _, _, _, cxx, ref in rows:
        print(f"  {name}: C++ rounds " + ", ".join(f"{x:.1f}" for x in cxx)
              + "; reference rounds " + ", ".join(f"{x:.1f}" for x in ref))


if __name__ == "__main__":
    main()
