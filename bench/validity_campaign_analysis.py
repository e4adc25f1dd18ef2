#!/usr/bin/env python3
"""Analysis of the validity campaign's CSV (bench/validity_campaign, docs/method.md §12).

    python3 bench/validity_campaign_analysis.py validity_campaign.csv [--limit 0.05]

Prints in Markdown:
  1. the quantiles (median, 90 %, 99 %, max) of |deviation| per compared output, the relative
     deviation of the Monte Carlo rms from the band-limited linear value of the same closed loop;
  2. for each candidate predictor, how well a threshold on it separates the cases whose
     deviation exceeds the limit (5 %) from the others: the area under the ROC curve, the best
     threshold (largest caught fraction minus false-alarm rate) with its caught fraction and
     false-alarm rate, and the lowest false-alarm rate of a threshold that catches every case.

Two kinds of case are examined. Per axle: the axle's stroke, tyre deflection, hysteretic
displacement z and control force against that axle's predictors. Per design: any compared
output against the design's predictor (the worse axle's). The damper's ζ is c / (2 sqrt(k (α + (1 − α) A) m)),
m the axle's share of the sprung mass: how much of the body mode's damping is viscous. Each is done for all compared
outputs and for the outputs a design study reports, i.e. without z (an internal variable of the
spring). A case is |relative| > limit; the variant "significant" also asks |standard errors| > 3
(the rule of simulate's `beyond`).
"""
import argparse
import math
import sys

import numpy as np
import pandas as pd

OUTPUTS = [
    ("front_stroke", "front suspension stroke"),
    ("rear_stroke", "rear suspension stroke"),
    ("front_tyre", "front tyre deflection"),
    ("rear_tyre", "rear tyre deflection"),
    ("front_z", "front hysteretic displacement z"),
    ("rear_z", "rear hysteretic displacement z"),
    ("heave_acc", "heave acceleration"),
    ("pitch_acc", "pitch acceleration"),
    ("front_force", "front control force"),
    ("rear_force", "rear control force"),
]
AXLE_OUTPUTS = ["stroke", "tyre", "z", "force"]


def damping_ratio(ok, axle):
    """The damper's share of critical damping of the axle's body mode as a quarter car: the axle's
    part of the sprung mass (lever rule) on the spring's small-amplitude stiffness k (α + (1 − α) A)."""
    other = "rear" if axle == "front" else "front"
    mass = ok["sprung_mass"] * ok[f"{other}_cg_distance"] / (ok["front_cg_distance"] + ok["rear_cg_distance"])
    stiffness = ok[f"{axle}_stiffness"] * (ok[f"{axle}_alpha"] + (1 - ok[f"{axle}_alpha"]) * ok[f"{axle}_A"])
    return ok[f"{axle}_damping"] / (2 * np.sqrt(stiffness * mass))


def quantile_table(ok):
    lines = ["| output | designs | median | 90 % | 99 % | max | > 5 % | > 5 % and > 3 s.e. | median s.e. |",
             "|---|---|---|---|---|---|---|---|---|"]
    for name, label in OUTPUTS:
        rel = ok[name + "_relative"]
        se = ok[name + "_standard_errors"]
        mask = rel.notna()
        if not mask.any():
            continue
        a = rel[mask].abs()
        q = a.quantile([0.5, 0.9, 0.99]).to_numpy()
        # The standard error of the relative deviation: relative / (deviation in standard errors).
        sel = (rel[mask] / se[mask]).abs().replace([np.inf], np.nan)
        big = (a > 0.05).sum()
        sig = ((a > 0.05) & (se[mask].abs() > 3)).sum()
        lines.append(f"| {label} | {mask.sum()} | {100*q[0]:.2f} % | {100*q[1]:.2f} % | {100*q[2]:.1f} % | "
                     f"{100*a.max():.1f} % | {big} | {sig} | {100*sel.median():.2f} % |")
    return "\n".join(lines)


def separation(score, case):
    """Threshold separation of boolean `case` by `score` (larger score = more suspect).
    Returns AUC, the best threshold (max TPR - FPR) with TPR and FPR, and the FPR of the
    largest threshold catching every case."""
    s = np.asarray(score, dtype=float)
    c = np.asarray(case, dtype=bool)
    keep = np.isfinite(s)
    s, c = s[keep], c[keep]
    pos, neg = c.sum(), (~c).sum()
    if pos == 0 or neg == 0:
        return None
    # AUC by the rank statistic (ties count half).
    ranks = pd.Series(s).rank().to_numpy()
    auc = (ranks[c].sum() - pos * (pos + 1) / 2) / (pos * neg)
    best = (-1, None, 0, 0)
    for t in np.unique(s):
        flagged = s >= t
        tpr = (flagged & c).sum() / pos
        fpr = (flagged & ~c).sum() / neg
        if tpr - fpr > best[0]:
            best = (tpr - fpr, t, tpr, fpr)
    t_all = s[c].min()
    fpr_all = ((s >= t_all) & ~c).sum() / neg
    return {"n": len(s), "pos": int(pos), "auc": auc, "threshold": best[1], "tpr": best[2],
            "fpr": best[3], "threshold_all": t_all, "fpr_all": fpr_all}


def predictor_rows(frame, case, predictors):
    """Markdown rows: one per predictor (label, values, direction, format)."""
    rows = []
    for label, values, direction, fmt in predictors:
        score = direction * np.asarray(values, dtype=float)
        r = separation(score, case)
        if r is None:
            rows.append(f"| {label} | – | – | – | – | – | – |")
            continue
        flip = direction < 0
        op = "<=" if flip else ">="
        t = direction * r["threshold"]
        ta = direction * r["threshold_all"]
        auc = r["auc"]
        rows.append(f"| {label} | {r['n']} ({r['pos']}) | {auc:.2f} | {op} {fmt(t)} | "
                    f"{100*r['tpr']:.0f} % / {100*r['fpr']:.0f} % | {op} {fmt(ta)} | {100*r['fpr_all']:.0f} % |")
    return rows


def g3(x):
    return f"{x:.3g}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("csv")
    parser.add_argument("--limit", type=float, default=0.05, help="relative deviation that makes a case")
    args = parser.parse_args()
    frame = pd.read_csv(args.csv)
    limit = args.limit
    ok = frame[frame["status"] == "ok"].copy()
    print(f"## Validity campaign: {args.csv}\n")
    counts = frame["status"].value_counts()
    print(", ".join(f"{k}: {v}" for k, v in counts.items()) +
          f"; {int((ok['law'] == 'preview_lqr').sum())} of the {len(ok)} simulated are controlled; "
          f"{frame['seconds'].sum():.0f} s in all\n")
    for status in counts.index:
        if status == "ok":
            continue
        for _, row in frame[frame["status"] == status].iterrows():
            print(f"- design {row['index']} {status}: {str(row['message'])[:160]}")
    print()

    print("### |Monte Carlo / band-limited linear − 1| per output\n")
    print(quantile_table(ok))
    print()

    # Per axle.
    axle_rows = []
    for axle in ("front", "rear"):
        part = pd.DataFrame({
            "axle": axle,
            "stroke_ratio": ok[f"{axle}_stroke_ratio"],
            "saturation": ok[f"{axle}_saturation"],
            "n": ok[f"{axle}_n"],
            "alpha": ok[f"{axle}_alpha"],
            "zeta": damping_ratio(ok, axle),
            "z_kurtosis": ok[f"{axle}_z_kurtosis"],
            "stroke_kurtosis": ok[f"{axle}_stroke_kurtosis"],
            "stroke_offset": ok[f"{axle}_stroke_offset"],
            "vdv_ratio": ok["vdv_gaussian_ratio"],
        })
        rel = np.column_stack([ok[f"{axle}_{o}_relative"].abs().fillna(0) for o in AXLE_OUTPUTS])
        se = np.column_stack([ok[f"{axle}_{o}_standard_errors"].abs().fillna(0) for o in AXLE_OUTPUTS])
        no_z = [i for i, o in enumerate(AXLE_OUTPUTS) if o != "z"]
        part["worst_all"] = rel.max(axis=1)
        part["worst_reported"] = rel[:, no_z].max(axis=1)
        part["sig_all"] = ((rel > limit) & (se > 3)).any(axis=1)
        part["sig_reported"] = ((rel[:, no_z] > limit) & (se[:, no_z] > 3)).any(axis=1)
        axle_rows.append(part)
    axles = pd.concat(axle_rows, ignore_index=True)

    # Per design: the worse axle's predictor.
    design = pd.DataFrame({
        "stroke_ratio": ok[["front_stroke_ratio", "rear_stroke_ratio"]].max(axis=1),
        "saturation": ok[["front_saturation", "rear_saturation"]].max(axis=1),
        "n": ok[["front_n", "rear_n"]].max(axis=1),
        "alpha": ok[["front_alpha", "rear_alpha"]].min(axis=1),
        "zeta": pd.concat([damping_ratio(ok, a) for a in ("front", "rear")], axis=1).min(axis=1),
        "z_kurtosis": ok[["front_z_kurtosis", "rear_z_kurtosis"]].min(axis=1),
        "stroke_kurtosis_dev": (ok[["front_stroke_kurtosis", "rear_stroke_kurtosis"]] - 3).abs().max(axis=1),
        "stroke_offset": ok[["front_stroke_offset", "rear_stroke_offset"]].max(axis=1),
        "vdv_ratio": ok["vdv_gaussian_ratio"],
        "passive": ok["law"] == "passive",
        "saturation_over_alpha": pd.concat([ok[f"{a}_saturation"] / ok[f"{a}_alpha"] for a in ("front", "rear")],
                                           axis=1).max(axis=1),
        "hysteretic_share": pd.concat([(1 - ok[f"{a}_alpha"]) * ok[f"{a}_saturation"] for a in ("front", "rear")],
                                      axis=1).max(axis=1),
    })
    names = [o for o, _ in OUTPUTS]
    reported = [o for o in names if not o.endswith("_z")]
    rel = ok[[o + "_relative" for o in names]].abs().fillna(0).to_numpy()
    se = ok[[o + "_standard_errors" for o in names]].abs().fillna(0).to_numpy()
    idx_rep = [names.index(o) for o in reported]
    design["worst_all"] = rel.max(axis=1)
    design["worst_reported"] = rel[:, idx_rep].max(axis=1)
    design["sig_all"] = ((rel > limit) & (se > 3)).any(axis=1)
    design["sig_reported"] = ((rel[:, idx_rep] > limit) & (se[:, idx_rep] > 3)).any(axis=1)

    header = ("| predictor | cases (> 5 %) | AUC | best threshold | caught / false alarms | "
              "threshold catching all | false alarms then |\n|---|---|---|---|---|---|---|")

    def axle_predictors(f):
        return [
            ("stroke rms / z_u (evaluate)", f["stroke_ratio"], +1, g3),
            ("σ_z / z_u (evaluate)", f["saturation"], +1, g3),
            ("(1 − α) σ_z / z_u (evaluate)", (1 - f["alpha"]) * f["saturation"], +1, g3),
            ("σ_z / (α z_u) (evaluate)", f["saturation"] / f["alpha"], +1, g3),
            ("n", f["n"], +1, g3),
            ("α", f["alpha"], -1, g3),
            ("damper's ζ", f["zeta"], -1, g3),
            ("kurtosis of z (Monte Carlo)", f["z_kurtosis"], -1, g3),
            ("|kurtosis of stroke − 3| (Monte Carlo)", (f["stroke_kurtosis"] - 3).abs(), +1, g3),
            ("stroke offset / rms (Monte Carlo)", f["stroke_offset"], +1, g3),
            ("|VDV / Gaussian VDV − 1| (Monte Carlo)", (f["vdv_ratio"] - 1).abs(), +1, g3),
        ]

    def design_predictors(f):
        return [
            ("max stroke rms / z_u (evaluate)", f["stroke_ratio"], +1, g3),
            ("max σ_z / z_u (evaluate)", f["saturation"], +1, g3),
            ("max (1 − α) σ_z / z_u (evaluate)", f["hysteretic_share"], +1, g3),
            ("max σ_z / (α z_u) (evaluate)", f["saturation_over_alpha"], +1, g3),
            ("max n", f["n"], +1, g3),
            ("min α", f["alpha"], -1, g3),
            ("min damper's ζ", f["zeta"], -1, g3),
            ("min kurtosis of z (Monte Carlo)", f["z_kurtosis"], -1, g3),
            ("max |kurtosis of stroke − 3| (Monte Carlo)", f["stroke_kurtosis_dev"], +1, g3),
            ("max stroke offset / rms (Monte Carlo)", f["stroke_offset"], +1, g3),
            ("|VDV / Gaussian VDV − 1| (Monte Carlo)", (f["vdv_ratio"] - 1).abs(), +1, g3),
        ]

    for title, frame_, preds in (("per axle (stroke, tyre, z, force of the axle)", axles, axle_predictors),
                                 ("per design (any compared output)", design, design_predictors)):
        for which, label in (("all", "all compared outputs"), ("reported", "without z")):
            case = frame_["worst_" + which] > limit
            sig = frame_["sig_" + which]
            print(f"### Separation {title}: {label}\n")
            print(f"{len(frame_)} samples, {int(case.sum())} with |deviation| > {100*limit:g} % "
                  f"({int(sig.sum())} of them also beyond 3 s.e.)\n")
            print(header)
            print("\n".join(predictor_rows(frame_, case, preds(frame_))))
            # The plausibility warning's fixed threshold (docs/spec.md): saturation above 0.5.
            flagged = frame_["saturation"] > 0.5
            print(f"\nThe plausibility warning (σ_z / z_u > 0.5) flags {int(flagged.sum())}: it catches "
                  f"{100*(flagged & case).sum()/max(case.sum(), 1):.0f} % of the cases with "
                  f"{100*(flagged & ~case).sum()/max((~case).sum(), 1):.0f} % false alarms.\n")

    # How the worst deviation grows with the cheapest predictor.
    print("### Worst |deviation| per design against max σ_z / z_u\n")
    bins = [0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.55, 0.6, 0.65]
    cut = pd.cut(design["saturation"], bins)
    print("| max σ_z / z_u | designs | median worst (without z) | max worst (without z) | median worst (all) | max worst (all) |")
    print("|---|---|---|---|---|---|")
    for interval, g in design.groupby(cut, observed=True):
        print(f"| {interval.left:g}–{interval.right:g} | {len(g)} | {100*g['worst_reported'].median():.2f} % | "
              f"{100*g['worst_reported'].max():.1f} % | {100*g['worst_all'].median():.2f} % | "
              f"{100*g['worst_all'].max():.1f} % |")
    print()

    # Where the cases of the reported outputs lie: controller and the softer spring's alpha.
    print("### Designs with a reported output (not z) beyond 5 %, by controller and min α\n")
    print("| | min α < 0.1 | 0.1–0.2 | 0.2–0.5 | ≥ 0.5 |\n|---|---|---|---|---|")
    alpha_bins = pd.cut(design["alpha"], [0, 0.1, 0.2, 0.5, 1.0001], right=False)
    for passive, label in ((True, "passive"), (False, "preview LQR")):
        cells = []
        for interval in alpha_bins.cat.categories:
            g = design[(design["passive"] == passive) & (alpha_bins == interval)]
            cells.append(f"{int((g['worst_reported'] > limit).sum())} of {len(g)}")
        print(f"| {label} | " + " | ".join(cells) + " |")
    print()
    return 0


if __name__ == "__main__":
    sys.exit(main())
