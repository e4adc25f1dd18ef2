#!/usr/bin/python3
"""Vectorized NumPy reference for the Monte Carlo run of `halfcar simulate`.

The C++ Monte Carlo throughput is compared against this: the same nonlinear half car (10
states, Bouc–Wen law for z with general n), the same controller (feedback gains of the
converged preview LQR from scipy_evaluate.py, feedforward from the previewed road by the exact
frequency response of the preview integral), the same road (Shinozuka–Jan lines with jitter,
rear input delayed by (a + b)/V) and classical RK4 at the same step, written the way a NumPy
user would: the realizations are the rows of one state array, and the road inputs are summed
line by line (exactly, through e^{i w (t_b + s)} = e^{i w t_b} e^{i w s} on blocks of samples)
instead of the C++'s FFT route. Random numbers come from NumPy, not the C++ generator, so
results agree with `halfcar simulate` statistically, not digit for digit.

Usage: /usr/bin/python3 bench/reference/numpy_rk4_monte_carlo.py [SPEC]
           [--realizations R] [--duration s] [--transient s] [--seed S] [--json] [--time]
           [--compare CXX_JSON]
  SPEC    default studies/seed_vehicle.json; its `monte_carlo` block (if any) sets the
          defaults of realizations, duration, time_step, transient, seed and the road lines
  --time  simulated seconds per wall second on one core for 16 realizations x 10 s (inputs
          and integration; the equivalent-linear solve is done before the clock starts)
  --compare  against `halfcar simulate SPEC -o CXX_JSON` of the same settings: both rms with
          their 95 % intervals, and z = difference / combined standard error (independent
          estimates of the same quantity: |z| < 2 about 95 % of the time)
"""
import os

# One core: the throughput is quoted per core.
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import json
import math
import pathlib
import sys
import time

import numpy as np
import scipy.linalg
import scipy.stats

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import scipy_evaluate as ev  # noqa: E402

# docs/simulation.md defaults of the `monte_carlo` block.
MC_DEFAULTS = {"realizations": 20, "duration": 100.0, "time_step": 1e-3, "transient": 10.0,
               "seed": 1, "frequencies": 1000, "cutoff_frequency": 100.0, "jitter": 0.05,
               "actuator": "active", "threads": 0}
SAMPLE_BLOCK = 256  # samples per block of the line summation


def monte_carlo_settings(spec, **overrides):
    mc = dict(MC_DEFAULTS)
    for key, value in spec.get("monte_carlo", {}).items():
        if key not in MC_DEFAULTS:
            raise ev.UnsupportedSpec(f"/monte_carlo/{key}: not supported by this reference")
        mc[key] = value
    if mc["actuator"] != "active":
        raise ev.UnsupportedSpec("/monte_carlo/actuator: only \"active\" is supported")
    mc.update({k: v for k, v in overrides.items() if v is not None})
    return mc


class Controller:
    """Feedback gains and preview data of the converged equivalent-linear design."""

    def __init__(self, result):
        d, g, D = result["_design"], result["_gains"], result["_D"]
        self.design = d
        self.feedback = g["feedback"]            # K, 2 x 10
        self.preview_input = g["preview_input"]  # R^-1 G', 2 x 10
        self.AcT = g["Ac"].T
        horizons = [g["front_horizon"], g["rear_horizon"] if g["rear_previewed"] else 0.0]
        self.previewed = [(T, g["S"] @ D[:, i], scipy.linalg.expm(self.AcT * T) @ (g["S"] @ D[:, i]))
                          for i, T in enumerate(horizons) if T > 0]
        self.previewed_wheels = [i for i, T in enumerate(horizons) if T > 0]

    def feedforward_response(self, omega):
        """u_ff per unit road-velocity phasor under each previewed wheel at omega [rad/s]:
        -R^-1 G' (Ac' + i w I)^-1 (e^{Ac' T} e^{i w T} - I) S d, shape (wheels, lines, 2)."""
        n = self.AcT.shape[0]
        shifted = self.AcT[None, :, :] + 1j * omega[:, None, None] * np.eye(n)[None]
        out = []
        for T, Sd, decayed_Sd in self.previewed:
            rhs = decayed_Sd[None, :] * np.exp(1j * omega * T)[:, None] - Sd[None, :]
            r = np.linalg.solve(shifted, rhs[:, :, None])[:, :, 0]
            out.append(-(r @ self.preview_input.T))
        return out


def sample_lines(omega, coefficients, h, count):
    """y_c(j h) = Re sum_k X_kc e^{i w_k j h}, j < count, summed exactly over the lines."""
    blocks = -(-count // SAMPLE_BLOCK)
    within = np.outer(np.arange(SAMPLE_BLOCK) * h, omega)                        # (m, k)
    starts = np.exp(1j * np.outer(np.arange(blocks) * SAMPLE_BLOCK * h, omega))   # (b, k)
    Z = starts[:, :, None] * coefficients[None, :, :]                            # (b, k, c)
    Z = Z.transpose(1, 0, 2).reshape(len(omega), -1)                             # (k, b c)
    # Real products on contiguous operands (a strided .real view bypasses BLAS).
    y = np.cos(within) @ np.ascontiguousarray(Z.real) - np.sin(within) @ np.ascontiguousarray(Z.imag)
    channels = coefficients.shape[1]
    y = y.reshape(SAMPLE_BLOCK, blocks, channels).transpose(1, 0, 2).reshape(-1, channels)
    return y[:count]


def realization_inputs(controller, mc, rng, steps):
    """Road velocities (front, rear) and feedforward forces (front, rear) of one road on the
    half-step grid t_j = j dt / 2, j = 0..2 steps: shape (2 steps + 1, 4)."""
    d = controller.design
    lines = int(mc["frequencies"])
    spacing = 2 * math.pi * mc["cutoff_frequency"] / lines
    phase = rng.uniform(0.0, 2 * math.pi, lines)
    nominal = (np.arange(lines) + 0.5) * spacing
    omega = nominal + (rng.uniform(0.0, 1.0, lines) - 0.5) * mc["jitter"] * spacing
    # a_k = sqrt(2 S_h(w_k) dw), S_h = 2 c V / w^2 one-sided, at the nominal frequency.
    amplitude = np.sqrt(4.0 * d["roughness"] * d["speed"] / nominal ** 2 * spacing)
    delay = (d["front"]["cg_distance"] + d["rear"]["cg_distance"]) / d["speed"]
    front_velocity = 1j * omega * amplitude * np.exp(1j * phase)
    rear_velocity = 1j * omega * amplitude * np.exp(1j * (phase - omega * delay))
    coefficients = np.zeros((lines, 4), complex)
    coefficients[:, 0], coefficients[:, 1] = front_velocity, rear_velocity
    for wheel, response in zip(controller.previewed_wheels,
                               controller.feedforward_response(omega)):
        coefficients[:, 2:] += response * (front_velocity, rear_velocity)[wheel][:, None]
    return sample_lines(omega, coefficients, 0.5 * mc["time_step"], 2 * steps + 1)


def simulate(result, mc, rng, timings=None):
    """Mean squares of the 12 outputs per realization (rows), averaged over t >= transient."""
    d = result["_design"]
    controller = Controller(result)
    dt = mc["time_step"]
    steps = int(round(mc["duration"] / dt))
    transient_steps = int(math.ceil(mc["transient"] / dt - 1e-9))
    R = int(mc["realizations"])
    start = time.perf_counter()
    inputs = np.stack([realization_inputs(controller, mc, rng, steps) for _ in range(R)], axis=1)
    inputs_done = time.perf_counter()

    # The mechanical rows of the model (rows 8-9, the Bouc–Wen law, are evaluated pointwise).
    A, G, D = ev.linear_half_car(d, 0.0, 0.0, 0.0, 0.0)
    A_T, G_T, D_T, K_T = A.T.copy(), G.T.copy(), D.T.copy(), controller.feedback.T.copy()
    laws = [d["front"]["bouc_wen"], d["rear"]["bouc_wen"]]
    a, b = d["front"]["cg_distance"], d["rear"]["cg_distance"]

    def bouc_wen(p, z, v):
        n = p["n"]
        return (p["A"] * v - p["beta"] * np.abs(z) ** n * v
                - p["gamma"] * np.abs(v) * z * np.abs(z) ** (n - 1))

    def rate(x, j):
        u = inputs[j, :, 2:] - x @ K_T
        dx = x @ A_T + u @ G_T + inputs[j, :, :2] @ D_T
        dx[:, ev.FRONT_Z] = bouc_wen(laws[0], x[:, ev.FRONT_Z],
                                     x[:, ev.FRONT_BODY_VEL] - x[:, ev.FRONT_WHEEL_VEL])
        dx[:, ev.REAR_Z] = bouc_wen(laws[1], x[:, ev.REAR_Z],
                                    x[:, ev.REAR_BODY_VEL] - x[:, ev.REAR_WHEEL_VEL])
        return dx, u

    x = np.zeros((R, ev.N_STATES))
    sums = np.zeros((R, 12))
    half = 0.5 * dt
    for n in range(steps + 1):
        k1, u = rate(x, 2 * n)
        if n >= transient_steps:
            heave = (b * k1[:, ev.FRONT_BODY_VEL] + a * k1[:, ev.REAR_BODY_VEL]) / (a + b)
            pitch = (k1[:, ev.FRONT_BODY_VEL] - k1[:, ev.REAR_BODY_VEL]) / (a + b)
            o = np.column_stack([
                x[:, ev.FRONT_TYRE], x[:, ev.REAR_TYRE], x[:, ev.FRONT_STROKE], x[:, ev.REAR_STROKE],
                x[:, ev.FRONT_Z], x[:, ev.REAR_Z],
                x[:, ev.FRONT_BODY_VEL] - x[:, ev.FRONT_WHEEL_VEL],
                x[:, ev.REAR_BODY_VEL] - x[:, ev.REAR_WHEEL_VEL], u, heave, pitch])
            sums += o * o
        if n == steps:
            break
        k2, _ = rate(x + half * k1, 2 * n + 1)
        k3, _ = rate(x + half * k2, 2 * n + 1)
        k4, _ = rate(x + dt * k3, 2 * n + 2)
        x = x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    if not np.all(np.isfinite(x)):
        raise ArithmeticError("time integration diverged (non-finite state)")
    if timings is not None:
        timings["inputs"] = inputs_done - start
        timings["integration"] = time.perf_counter() - inputs_done
    return sums / (steps + 1 - transient_steps)


def pool_rms(mean_squares, level=0.95):
    """rms, its standard error (delta method) and the Student-t interval, per output."""
    R = mean_squares.shape[0]
    m = mean_squares.mean(axis=0)
    se_m = mean_squares.std(axis=0, ddof=1) / math.sqrt(R)
    t = scipy.stats.t.ppf(0.5 * (1 + level), R - 1)
    rms = np.sqrt(m)
    return {"rms": rms, "stderr": np.where(rms > 0, se_m / (2 * rms), 0.0),
            "lower": np.sqrt(np.maximum(m - t * se_m, 0.0)), "upper": np.sqrt(m + t * se_m)}


def _tree(values):
    out = {"front": {}, "rear": {}, "body": {}}
    for (group, name), v in zip(ev.OUTPUTS, values):
        out[group][name] = float(v)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("spec", nargs="?", default=str(ev.DEFAULT_SPEC))
    parser.add_argument("--realizations", type=int)
    parser.add_argument("--duration", type=float, help="[s] per realization, transient included")
    parser.add_argument("--transient", type=float, help="[s] discarded start")
    parser.add_argument("--seed", type=int)
    parser.add_argument("--json", action="store_true", help="print rms, rms_stderr, rms_ci95")
    parser.add_argument("--time", action="store_true",
                        help="simulated s per wall s on one core, 16 realizations x 10 s")
    parser.add_argument("--compare", metavar="CXX_JSON", help="`halfcar simulate` output")
    args = parser.parse_args()
    spec = json.loads(pathlib.Path(args.spec).read_text())
    try:
        result = ev.evaluate(spec)
        if args.time:
            mc = monte_carlo_settings(spec, realizations=16, duration=10.0, transient=1.0,
                                      seed=args.seed)
        else:
            mc = monte_carlo_settings(spec, realizations=args.realizations,
                                      duration=args.duration, transient=args.transient,
                                      seed=args.seed)
    except ev.UnsupportedSpec as e:
        sys.exit(f"numpy_rk4_monte_carlo: unsupported spec {args.spec}: {e}")
    rng = np.random.default_rng(int(mc["seed"]))
    timings = {}
    start = time.perf_counter()
    mean_squares = simulate(result, mc, rng, timings)
    wall = time.perf_counter() - start
    simulated = mc["realizations"] * mc["duration"]
    if args.time:
        print(f"{simulated / wall:.1f} simulated s per wall s on one core "
              f"({mc['realizations']} x {mc['duration']:g} s in {wall:.2f} s: inputs "
              f"{timings['inputs']:.2f} s, RK4 {timings['integration']:.2f} s)")
        return
    s = pool_rms(mean_squares)
    if args.json:
        print(json.dumps({"rms": _tree(s["rms"]), "rms_stderr": _tree(s["stderr"]),
                          "rms_ci95": {g: {k: [lo, hi] for (k, lo), hi in
                                           zip(_tree(s["lower"])[g].items(),
                                               _tree(s["upper"])[g].values())}
                                       for g in ("front", "rear", "body")},
                          "realizations": mc["realizations"], "duration": mc["duration"],
                          "wall_time": wall,
                          "simulated_seconds_per_wall_second": simulated / wall}, indent=2))
        return
    if args.compare:
        cxx = json.loads(pathlib.Path(args.compare).read_text())
        print(f"{mc['realizations']} x {mc['duration']:g} s each; C++ {cxx['realizations']} x "
              f"{cxx['monte_carlo']['duration']:g} s")
        print(f"{'output':32s} {'reference rms [95 %]':>38s} {'C++ rms [95 %]':>38s} {'z':>6s}")
        for i, (group, name) in enumerate(ev.OUTPUTS):
            c, se = cxx["rms"][group][name], cxx["rms_stderr"][group][name]
            lo, hi = cxx["rms_ci95"][group][name]
            z = (s["rms"][i] - c) / math.hypot(s["stderr"][i], se)
            print(f"{group + '.' + name:32s} {s['rms'][i]:12.6g} [{s['lower'][i]:10.6g}, "
                  f"{s['upper'][i]:10.6g}] {c:12.6g} [{lo:10.6g}, {hi:10.6g}] {z:6.2f}")
        return
    linear = result["rms"]
    print(f"{mc['realizations']} realizations x {mc['duration']:g} s (transient "
          f"{mc['transient']:g} s), dt {mc['time_step']:g} s, {wall:.1f} s wall")
    print(f"{'output':32s} {'rms':>12s} {'95 % interval':>27s} {'equiv. linear':>13s}")
    for i, (group, name) in enumerate(ev.OUTPUTS):
        print(f"{group + '.' + name:32s} {s['rms'][i]:12.6g} [{s['lower'][i]:12.6g}, "
              f"{s['upper'][i]:12.6g}] {linear[group][name]:13.6g}")


if __name__ == "__main__":
    main()
