# %% [markdown]
# # Preview distance: a sweep from Python, and a small Pareto study
#
# A notebook-style script (cells start with `# %%`; editors such as VS Code and Spyder run them
# one by one). It sweeps the preview distance of the seed vehicle at three speeds with
# `halfcar.evaluate` on a thread pool, plots the rms responses with matplotlib, and runs a small
# Pareto study of comfort against road holding with `halfcar.run_study`.
#
# Run: `PYTHONPATH=build/python /usr/bin/python3 examples/preview_sweep.py [OUT_DIR]`
# (writes OUT_DIR/preview_sweep.png and OUT_DIR/pareto.png; default: the current directory).
# As a notebook: `/usr/bin/python3 examples/to_notebook.py examples/preview_sweep.py
# examples/preview_sweep.ipynb`, then open it from examples/ (or set HALFCAR_SOURCE_DIR).

# %%
import concurrent.futures
import copy
import os
import pathlib
import sys

import matplotlib

SCRIPT = "__file__" in globals()  # run as a script, not as a notebook
if SCRIPT:
    matplotlib.use("Agg")  # files only; a notebook shows the figures too
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import halfcar

# The source tree and where the figures go: a script's OUT_DIR argument, a notebook's folder.
if SCRIPT:
    ROOT = pathlib.Path(__file__).resolve().parents[1]
    OUT = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else pathlib.Path(".")
else:
    ROOT = pathlib.Path(os.environ.get("HALFCAR_SOURCE_DIR", pathlib.Path.cwd().parent))
    OUT = pathlib.Path(".")
seed = halfcar.load_spec(ROOT / "studies" / "seed_vehicle.json")

# %% [markdown]
# ## The sweep
# One design spec per (speed, preview distance); `evaluate` releases the GIL, so a thread pool
# runs them on all cores. Every number of the result is addressed as in the CLI's JSON.

# %%
speeds = [10.0, 20.0, 30.0]  # [m/s]
previews = np.linspace(0.0, 5.0, 21)  # [m]


def design(speed, preview):
    spec = copy.deepcopy(seed)
    spec["road"]["speed"] = speed
    spec["control"]["preview_distance"] = preview
    return spec


points = [(v, p) for v in speeds for p in previews]
with concurrent.futures.ThreadPoolExecutor() as pool:
    results = list(pool.map(lambda vp: halfcar.evaluate(design(*vp)), points))

sweep = pd.DataFrame({
    "speed": [v for v, _ in points],
    "preview_distance": [p for _, p in points],
    "performance_index": [r["performance_index"] for r in results],
    "front_tyre_deflection": [r["rms"]["front"]["tyre_deflection"] for r in results],
    "heave_acceleration": [r["rms"]["body"]["heave_acceleration"] for r in results],
})
best = sweep.loc[sweep.groupby("speed")["performance_index"].idxmin()]
for _, row in best.iterrows():
    print(f"V = {row.speed:4.0f} m/s: optimal preview {row.preview_distance:.2f} m "
          f"(performance index {row.performance_index:.4g})")

# %%
fig, axes = plt.subplots(1, 3, figsize=(14, 4.2), constrained_layout=True)
for speed, group in sweep.groupby("speed"):
    label = f"V = {speed:.0f} m/s"
    axes[0].plot(group.preview_distance, group.performance_index, marker="o", ms=3, label=label)
    axes[1].plot(group.preview_distance, 1e3 * group.front_tyre_deflection, marker="o", ms=3,
                 label=label)
    axes[2].plot(group.preview_distance, group.heave_acceleration, marker="o", ms=3, label=label)
axes[0].set_ylabel("performance index E[z'Qz + u'Ru] [-]")
axes[1].set_ylabel("rms front tyre deflection [mm]")
axes[2].set_ylabel("rms body heave acceleration [m/s$^2$]")
for ax in axes:
    ax.set_xlabel("preview distance $P_d$ [m]")
    ax.grid(alpha=0.3)
    ax.legend()
fig.suptitle("Seed vehicle, preview LQR: the useful preview distance grows with speed")
fig.savefig(OUT / "preview_sweep.png", dpi=110)

# %% [markdown]
# ## A small Pareto study
# Ride comfort against road holding over the front and rear tyre-deflection weights at 2 m
# preview (the shipped studies/comfort_vs_road_holding.json varies more, with 30 points). The
# study is a dict; `out=None` runs it in a temporary folder and returns the tables.

# %%
study = {
    "name": "comfort_vs_road_holding_small",
    **{block: seed[block] for block in ("vehicle", "road", "control")},
    "study": {
        "kind": "pareto",
        "variables": [
            {"path": "/control/weights/front/tyre_deflection", "lower": 1, "upper": 1e5,
             "initial": 10, "scale": "log"},
            {"path": "/control/weights/rear/tyre_deflection", "lower": 1, "upper": 1e5,
             "initial": 10, "scale": "log"},
        ],
        "objectives": [{"metric": "/rms/body/heave_acceleration"},
                       {"metric": "/rms/front/tyre_deflection"}],
        "optimizer": {"library": "ipopt", "relative_tolerance": 1e-6, "max_evaluations": 500},
        "pareto": {"method": "epsilon_constraint", "points": 8},
    },
}
pareto = halfcar.run_study(study, progress=False)
front = pareto.pareto.sort_values("/rms/front/tyre_deflection")
knee = pareto.summary["pareto"]["knee"]["metrics"]
print(f"{len(front)} non-dominated designs from {len(pareto.evaluations)} evaluations; knee at "
      f"{knee['/rms/body/heave_acceleration']:.3f} m/s^2, "
      f"{1e3 * knee['/rms/front/tyre_deflection']:.2f} mm")

# %%
fig, ax = plt.subplots(figsize=(6, 4.5), constrained_layout=True)
ax.plot(1e3 * front["/rms/front/tyre_deflection"], front["/rms/body/heave_acceleration"],
        marker="o", label="Pareto front")
ax.plot(1e3 * knee["/rms/front/tyre_deflection"], knee["/rms/body/heave_acceleration"], "r*",
        ms=14, label="knee")
ax.set_xlabel("rms front tyre deflection [mm]")
ax.set_ylabel("rms body heave acceleration [m/s$^2$]")
ax.set_title("Comfort against road holding, 20 m/s, 2 m preview")
ax.grid(alpha=0.3)
ax.legend()
fig.savefig(OUT / "pareto.png", dpi=110)
