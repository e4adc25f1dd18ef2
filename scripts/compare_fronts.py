#!/usr/bin/env python3
"""Two Pareto fronts of the same two objectives (both minimized), side by side.

Usage: scripts/compare_fronts.py FIRST SECOND [--levels N]
FIRST and SECOND are study results folders (their pareto.csv) or pareto.csv files.

Prints, as Markdown:
- each front's hypervolume against one common reference point, the worst value of each
  objective over both fronts (a study's own summary.json measures against its own front's
  worst point, so those two figures do not compare);
- the best first objective each front reaches at equal second objective, at N levels of the
  second spread over the range both fronts cover (linear interpolation between a front's
  points; a front is monotone, so that is its value at that level).
"""
import argparse
import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd


def read_front(path):
    path = Path(path)
    csv = path / "pareto.csv" if path.is_dir() else path
    if not csv.is_file():
        sys.exit(f"compare_fronts: {csv}: no such file (a study results folder or a pareto.csv)")
    return pd.read_csv(csv), csv


def objectives(csv):
    """The objective columns of pareto.csv: those the study spec in summary.json beside it names."""
    summary = csv.parent / "summary.json"
    if not summary.is_file():
        sys.exit(f"compare_fronts: {summary}: not found, so the objectives of {csv} are unknown")
    study = json.loads(summary.read_text())["study"]["study"]
    return [o["metric"] for o in study["objectives"]]


def hypervolume(points, reference):
    """Area dominated by `points` (n x 2, minimized) and bounded by `reference`."""
    p = points[np.all(points <= reference, axis=1)]
    p = p[np.argsort(p[:, 0])]
    area, best_second = 0.0, reference[1]
    for x, y in p:
        if y < best_second:
            area += (reference[0] - x) * (best_second - y)
            best_second = y
    return area


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("first")
    parser.add_argument("second")
    parser.add_argument("--levels", type=int, default=5)
    args = parser.parse_args()
    if args.levels < 2:
        sys.exit(f"compare_fronts: --levels {args.levels}: at least 2")
    (a, a_csv), (b, b_csv) = read_front(args.first), read_front(args.second)
    oa, ob = objectives(a_csv), objectives(b_csv)
    if oa != ob or len(oa) != 2:
        sys.exit(f"compare_fronts: the fronts' objectives differ or are not two: {oa} against {ob}")
    f1, f2 = oa
    pa, pb = a[[f1, f2]].to_numpy(), b[[f1, f2]].to_numpy()
    reference = np.maximum(pa.max(axis=0), pb.max(axis=0))
    ha, hb = hypervolume(pa, reference), hypervolume(pb, reference)
    print(f"Reference point: {f1} = {reference[0]:.6g}, {f2} = {reference[1]:.6g}\n")
    print("| front | points | hypervolume |")
    print("|---|---|---|")
    print(f"| {a_csv.parent.name} | {len(pa)} | {ha:.6g} |")
    print(f"| {b_csv.parent.name} | {len(pb)} | {hb:.6g} ({hb / ha:.3g}x) |\n")
    low = max(pa[:, 1].min(), pb[:, 1].min())
    high = min(pa[:, 1].max(), pb[:, 1].max())
    if not low < high:
        print(f"The fronts cover no common range of {f2}.")
        return
    print(f"| {f2} | {f1}, {a_csv.parent.name} | {f1}, {b_csv.parent.name} | change |")
    print("|---|---|---|---|")
    for level in np.linspace(low, high, args.levels):
        va = np.interp(level, *pa[np.argsort(pa[:, 1])][:, ::-1].T)
        vb = np.interp(level, *pb[np.argsort(pb[:, 1])][:, ::-1].T)
        print(f"| {level:.4g} | {va:.4g} | {vb:.4g} | {100 * (vb / va - 1):+.1f} % |")


if __name__ == "__main__":
    main()
