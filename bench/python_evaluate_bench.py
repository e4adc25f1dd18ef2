#!/usr/bin/python3
"""halfcar.evaluate from Python against the C++ benchmark of the same design.

The C++ figure is BM_EvaluateSeedVehicle/0 of bench/evaluate_bench (SolveEquivalentLinearization
of studies/seed_vehicle.json); the Python figure is one halfcar.evaluate(dict) call on the same
spec, i.e. the solve plus reading the spec, writing the result document and converting both
between Python and JSON. Both are medians, measured alternately in one run. The target:
Python <= 1.1 x C++ + 20 us.

Usage: PYTHONPATH=build/python /usr/bin/python3 bench/python_evaluate_bench.py \
           [--cxx build/bench/evaluate_bench] [--rounds 5]
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import time

import halfcar

ROOT = pathlib.Path(__file__).resolve().parents[1]


def cxx_median_us(binary, repetitions):
    out = subprocess.run(
        [binary, "--benchmark_filter=^BM_EvaluateSeedVehicle/0$",
         f"--benchmark_repetitions={repetitions}", "--benchmark_min_time=0.3",
         "--benchmark_format=json"], capture_output=True, text=True, check=True).stdout
    runs = [b for b in json.loads(out)["benchmarks"] if b.get("run_type") == "iteration"]
    factor = {"ns": 1e-3, "us": 1.0, "ms": 1e3}[runs[0]["time_unit"]]
    return statistics.median(b["real_time"] * factor for b in runs)


def python_median_us(spec, samples, calls):
    times = []
    for _ in range(samples):
        start = time.perf_counter()
        for _ in range(calls):
            halfcar.evaluate(spec)
        times.append((time.perf_counter() - start) / calls * 1e6)
    return statistics.median(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cxx", default=str(ROOT / "build" / "bench" / "evaluate_bench"))
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    spec = json.loads((ROOT / "studies" / "seed_vehicle.json").read_text())
    for _ in range(50):
        halfcar.evaluate(spec)  # warm up
    cxx, py = [], []
    for _ in range(args.rounds):
        cxx.append(cxx_median_us(args.cxx, 5))
        py.append(python_median_us(spec, 5, 400))
    c, p = statistics.median(cxx), statistics.median(py)
    budget = 1.1 * c + 20
    print(f"C++    BM_EvaluateSeedVehicle/0 median: {c:8.1f} us  (rounds: "
          + ", ".join(f"{x:.1f}" for x in cxx) + ")")
    print(f"Python halfcar.evaluate(dict)   median: {p:8.1f} us  (rounds: "
          + ", ".join(f"{x:.1f}" for x in py) + ")")
    print(f"ratio {p / c:.3f}, overhead {p - c:+.1f} us; budget 1.1 x C++ + 20 us = {budget:.1f} us: "
          + ("within" if p <= budget else "OVER"))


if __name__ == "__main__":
    main()
