#!/usr/bin/env python3
"""Compares two results folders file by file, ignoring wall-time fields.

Usage: scripts/compare_results.py EXPECTED_DIR ACTUAL_DIR
CSV and JSON files must agree exactly (same text of every number) apart from the columns and
keys that hold wall times and the `parallel` record of how a run was spread (ranks, threads
per rank); exit status 1 lists the files and fields that differ.
"""
import csv
import json
import pathlib
import sys

WALL_TIME_KEYS = {"wall_time", "wall_time_s", "solve_seconds", "simulated_seconds_per_wall_second",
                  "parallel"}


def strip_json(value):
    if isinstance(value, dict):
        return {k: strip_json(v) for k, v in value.items() if k not in WALL_TIME_KEYS}
    if isinstance(value, list):
        return [strip_json(v) for v in value]
    return value


def compare_csv(a, b):
    ra, rb = list(csv.reader(open(a))), list(csv.reader(open(b)))
    if not ra or not rb or ra[0] != rb[0] or len(ra) != len(rb):
        return ["header or row count"]
    keep = [i for i, name in enumerate(ra[0]) if name not in WALL_TIME_KEYS]
    diffs = []
    for n, (x, y) in enumerate(zip(ra[1:], rb[1:]), start=2):
        for i in keep:
            if x[i] != y[i]:
                diffs.append(f"line {n} column {ra[0][i]}: {x[i]} != {y[i]}")
    return diffs


def main(expected, actual):
    expected, actual = pathlib.Path(expected), pathlib.Path(actual)
    failures = []
    for a in sorted(expected.rglob("*")):
        if a.suffix not in (".csv", ".json") or not a.is_file():
            continue
        b = actual / a.relative_to(expected)
        if not b.exists():
            failures.append(f"{b}: missing")
            continue
        if a.suffix == ".csv":
            diffs = compare_csv(a, b)
        else:
            diffs = [] if strip_json(json.load(open(a))) == strip_json(json.load(open(b))) else ["content"]
        failures += [f"{a.relative_to(expected)}: {d}" for d in diffs[:5]]
    print("\n".join(failures) if failures else f"{expected} and {actual} agree (wall times aside)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:3]))
