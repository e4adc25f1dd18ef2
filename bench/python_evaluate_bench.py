#!/usr/bin/python3
"""halfcar.evaluate from Python against the C++ benchmark of the same design.

The C++ figure is BM_EvaluateSeedVehicle/0 of bench/evaluate_bench (SolveEquivalentLinearization
of studies/seed_vehicle.json); the Python figure is one halfcar.evaluate(dict) call on the same
spec, i.e. the solve plus reading the spec, writing the result document and converting both
between Python and JSON. Both are medians, measured alternately in one run. The target:
Python <= 1.1 x C++ + 20 us.

With --threads: 80 evaluations in one thread against the same 80 in two threads
(ThreadPoolExecutor), alternately, with what the machine gives two processes of pure Python
measured around each round (about 2 when both cores are free). Target: >= 1.7 x with two free
cores.

Usage: PYTHONPATH=build/python /usr/bin/python3 bench/python_evaluate_bench.py \
           [--cxx build/bench/evaluate_bench] [--rounds 5] [--threads]
"""
import argparse
import concurrent.futures
import json
import multiprocessing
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


def _spin(_):
    sum(range(3_000_000))


def machine_parallelism():
    """Two pieces of pure-Python work: one process's time over two processes' time."""
    with multiprocessing.get_context("fork").Pool(2) as pool:
        pool.map(_spin, range(2))  # start-up
        start = time.perf_counter()
        pool.map(_spin, range(2), chunksize=1)
        two = time.perf_counter() - start
    start = time.perf_counter()
    _spin(0), _spin(1)
    return (time.perf_counter() - start) / two


def thread_speedups(spec, rounds):
    work = []
    for i in range(80):
        s = json.loads(json.dumps(spec))
        s["road"]["speed"] = 10 + 20 * i / 79
        s["control"]["preview_distance"] = 0.5 + (i % 7) * 0.5
        work.append(s)

    def run(part):
        for s in part:
            halfcar.evaluate(s)

    rows = []
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        pool.submit(time.sleep, 0).result()
        for _ in range(rounds):
            before = machine_parallelism()
            start = time.perf_counter()
            run(work)
            one = time.perf_counter() - start
            start = time.perf_counter()
            list(pool.map(run, [work[0::2], work[1::2]]))
            two = time.perf_counter() - start
            rows.append((one / two, min(before, machine_parallelism())))
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cxx", default=str(ROOT / "build" / "bench" / "evaluate_bench"))
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--threads", action="store_true",
                        help="two threads against one instead of C++ against Python")
    args = parser.parse_args()
    spec = json.loads((ROOT / "studies" / "seed_vehicle.json").read_text())
    for _ in range(50):
        halfcar.evaluate(spec)  # warm up
    if args.threads:
        rows = thread_speedups(spec, max(args.rounds, 5) * 2)
        for speedup, machine in rows:
            print(f"2 threads {speedup:.2f} x 1 thread; machine gave 2 processes {machine:.2f} x")
        free = [s for s, m in rows if m >= 1.85]
        print(f"median {statistics.median(s for s, _ in rows):.2f} x over {len(rows)} rounds; "
              + (f"{statistics.median(free):.2f} x in the {len(free)} with two free cores"
                 if free else "no round had two free cores"))
        return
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
