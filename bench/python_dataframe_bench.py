#!/usr/bin/python3
"""Reading a 10,000-row study into pandas: halfcar.read_results of a sweep of 100 x 100
designs (evaluations.csv of 10,000 rows and about 35 columns into a DataFrame).

The study is run once into a scratch folder (about a second per thousand designs on two
threads), then read back several times; the median read time is reported against the target
of 0.2 s, next to pandas.read_csv of the same file for comparison.

Usage: PYTHONPATH=build/python /usr/bin/python3 bench/python_dataframe_bench.py [--keep DIR]
"""
import argparse
import pathlib
import statistics
import tempfile
import time

import pandas as pd

import halfcar

ROOT = pathlib.Path(__file__).resolve().parents[1]


def study():
    spec = halfcar.load_spec(ROOT / "studies" / "seed_vehicle.json")
    spec["name"] = "dataframe_bench"
    spec["study"] = {
        "kind": "sweep",
        "threads": 2,
        "variables": [
            {"path": "/road/speed", "values": [5 + 25 * i / 99 for i in range(100)]},
            {"path": "/control/preview_distance", "values": [5 * i / 99 for i in range(100)]},
        ],
    }
    return spec


def median_time(f, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--keep", help="run the study into this folder (resumes) and keep it")
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        out = pathlib.Path(args.keep or scratch)
        start = time.perf_counter()
        result = halfcar.run_study(study(), out=out, progress=False, plots=False)
        print(f"study: {len(result.evaluations)} evaluations in {time.perf_counter() - start:.1f} s")
        read = median_time(lambda: halfcar.read_results(out), args.repeats)
        pandas = median_time(lambda: pd.read_csv(out / "evaluations.csv",
                                                 float_precision="round_trip"), args.repeats)
        shape = result.evaluations.shape
        print(f"halfcar.read_results: {read:.3f} s for a {shape[0]} x {shape[1]} DataFrame "
              f"(target < 0.2 s: {'met' if read < 0.2 else 'MISSED'})")
        print(f"pandas.read_csv(float_precision='round_trip') of the same file: {pandas:.3f} s")


if __name__ == "__main__":
    main()
