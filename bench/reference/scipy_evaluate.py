#!/usr/bin/python3
"""Plain SciPy reference for `halfcar evaluate` of studies/seed_vehicle.json.

The C++ evaluate is timed against this: the same method (docs/method.md §1-5) written the way a
SciPy user would, with no warm starts, no Anderson acceleration and library routines for the
Riccati (solve_continuous_are) and tail Lyapunov (solve_continuous_lyapunov) equations:

  (C_f, K_f, C_r, K_r) -> linear half car -> preview LQR -> rms by the spectral decomposition
  of the road-step response -> Gaussian (v, z) statistics -> (C, K), plain fixed-point
  iteration to the C++ tolerance (1e-10 on the physical scale of §5).

evaluate(spec) is the work BM_EvaluateSeedVehicle/0 times (the fixed point and the output
covariance at it); the printed result adds the ISO 2631-1 weighted body accelerations (§10), by
the same spectral route on the closed loop with the weighting filters appended.

Only specs of the seed vehicle's shape are accepted (preview LQR, roughness given as c, no
linearization options, no body points or bump stops); a `monte_carlo` block is ignored, as
`evaluate` does.

Usage: /usr/bin/python3 bench/reference/scipy_evaluate.py [SPEC] [--json] [--time N]
           [--compare CXX_JSON]
  SPEC       default studies/seed_vehicle.json
  --json     print the result as JSON (the `evaluate` key layout) instead of a table
  --time N   median wall time of N evaluate(spec) calls after one warm-up [us]
  --compare  relative difference of every value against `halfcar evaluate SPEC` output
"""
import argparse
import copy
import json
import math
import os
import pathlib
import statistics
import sys
import time

# One core, as the C++ benchmark runs: threaded BLAS only adds overhead on 10 x 10 matrices.
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np
import scipy.linalg
import scipy.special

ROOT = pathlib.Path(__file__).resolve().parents[2]
DEFAULT_SPEC = ROOT / "studies" / "seed_vehicle.json"

# The C++ defaults of LinearizationOptions (src/solver/statistical_linearization.h) and the
# K floor of §5 (kRateFloor in statistical_linearization.cc).
TOLERANCE = 1e-10
MAX_ITERATIONS = 200
RATE_FLOOR = 1e-6

# State order (src/model/half_car_model.h).
FRONT_TYRE, FRONT_STROKE, FRONT_WHEEL_VEL, FRONT_BODY_VEL = 0, 1, 2, 3
REAR_TYRE, REAR_STROKE, REAR_WHEEL_VEL, REAR_BODY_VEL = 4, 5, 6, 7
FRONT_Z, REAR_Z = 8, 9
N_STATES = 10

# Output order (src/response/half_car_response.h) and where each sits in the rms tree.
OUTPUTS = [
    ("front", "tyre_deflection"), ("rear", "tyre_deflection"),
    ("front", "suspension_stroke"), ("rear", "suspension_stroke"),
    ("front", "hysteretic_displacement"), ("rear", "hysteretic_displacement"),
    ("front", "stroke_velocity"), ("rear", "stroke_velocity"),
    ("front", "control_force"), ("rear", "control_force"),
    ("body", "heave_acceleration"), ("body", "pitch_acceleration"),
]
(O_FRONT_TYRE, O_REAR_TYRE, O_FRONT_STROKE, O_REAR_STROKE, O_FRONT_Z, O_REAR_Z,
 O_FRONT_VEL, O_REAR_VEL, O_FRONT_FORCE, O_REAR_FORCE, O_HEAVE, O_PITCH) = range(12)

# ISO 2631-1 total value: seat-surface pitch factor [m/rad] (src/response/iso2631_weighting.h).
PITCH_FACTOR = 0.40

_AXLE_KEYS = {"cg_distance", "unsprung_mass", "tyre_stiffness", "damping", "stiffness", "alpha",
              "bouc_wen"}
_BOUC_WEN_KEYS = {"A", "beta", "gamma", "n"}
_WEIGHT_KEYS = {"tyre_deflection", "suspension_stroke", "control_force"}


class UnsupportedSpec(ValueError):
    """The spec uses something this reference does not implement."""


def _require_keys(obj, keys, where, optional=()):
    if not isinstance(obj, dict):
        raise UnsupportedSpec(f"{where}: expected an object")
    missing = set(keys) - set(obj)
    extra = set(obj) - set(keys) - set(optional)
    if missing or extra:
        raise UnsupportedSpec(
            f"{where}: this reference supports only the seed vehicle's keys"
            + (f"; missing {sorted(missing)}" if missing else "")
            + (f"; unsupported {sorted(extra)}" if extra else ""))


def read_spec(spec):
    """Checks that `spec` (a dict) has the seed vehicle's shape; returns it normalized to floats."""
    _require_keys(spec, {"vehicle", "road", "control"}, "spec", optional={"monte_carlo"})
    v = spec["vehicle"]
    _require_keys(v, {"sprung_mass", "pitch_inertia", "front", "rear"}, "/vehicle")
    axles = {}
    for side in ("front", "rear"):
        a = v[side]
        _require_keys(a, _AXLE_KEYS, f"/vehicle/{side}")
        _require_keys(a["bouc_wen"], _BOUC_WEN_KEYS, f"/vehicle/{side}/bouc_wen")
        axles[side] = {k: float(a[k]) for k in _AXLE_KEYS - {"bouc_wen"}}
        axles[side]["bouc_wen"] = {k: float(a["bouc_wen"][k]) for k in _BOUC_WEN_KEYS}
        if axles[side]["bouc_wen"]["n"] < 1:
            raise UnsupportedSpec(f"/vehicle/{side}/bouc_wen/n: must be >= 1")
    _require_keys(spec["road"], {"roughness", "speed"}, "/road")
    c = spec["control"]
    _require_keys(c, {"law", "preview_distance", "wheelbase_preview", "weights"}, "/control")
    if c["law"] != "preview_lqr":
        raise UnsupportedSpec(f"/control/law: only \"preview_lqr\" is supported, not {c['law']!r}")
    weights = {}
    for side in ("front", "rear"):
        w = c["weights"][side]
        _require_keys(w, _WEIGHT_KEYS, f"/control/weights/{side}")
        weights[side] = {k: float(w[k]) for k in _WEIGHT_KEYS}
    body = c["weights"].get("body", {})
    _require_keys(body, set(), "/control/weights/body",
                  optional={"heave_acceleration", "pitch_acceleration"})
    weights["body"] = {k: float(body.get(k, 0.0)) for k in ("heave_acceleration", "pitch_acceleration")}
    return {
        "sprung_mass": float(v["sprung_mass"]), "pitch_inertia": float(v["pitch_inertia"]),
        "front": axles["front"], "rear": axles["rear"],
        "roughness": float(spec["road"]["roughness"]), "speed": float(spec["road"]["speed"]),
        "preview_distance": float(c["preview_distance"]),
        "wheelbase_preview": bool(c["wheelbase_preview"]), "weights": weights,
    }


# --- Model (docs/method.md §1) -------------------------------------------------------------

def linear_half_car(d, C_f, K_f, C_r, K_r):
    """A, G, D of the equivalent linear half car: Bouc–Wen rows replaced by dz/dt = C s' + K z."""
    a, b = d["front"]["cg_distance"], d["rear"]["cg_distance"]
    M, I = d["sprung_mass"], d["pitch_inertia"]
    delta, eta, zeta = 1 / M + a * a / I, 1 / M - a * b / I, 1 / M + b * b / I
    mobility = [[delta, eta], [eta, zeta]]  # body acceleration above axle j per force at axle i
    A = np.zeros((N_STATES, N_STATES))
    G = np.zeros((N_STATES, 2))
    D = np.zeros((N_STATES, 2))
    rows = [(FRONT_TYRE, FRONT_STROKE, FRONT_WHEEL_VEL, FRONT_BODY_VEL, FRONT_Z),
            (REAR_TYRE, REAR_STROKE, REAR_WHEEL_VEL, REAR_BODY_VEL, REAR_Z)]
    for i, side in enumerate(("front", "rear")):
        p = d[side]
        tyre, stroke, wheel, body, z = rows[i]
        A[tyre, wheel] = 1.0
        D[tyre, i] = -1.0
        A[stroke, body], A[stroke, wheel] = 1.0, -1.0
        # Passive suspension force magnitude P = c s' + alpha k s + (1 - alpha) k z.
        P = np.zeros(N_STATES)
        P[body], P[wheel] = p["damping"], -p["damping"]
        P[stroke] = p["alpha"] * p["stiffness"]
        P[z] = (1 - p["alpha"]) * p["stiffness"]
        m = p["unsprung_mass"]
        A[wheel] += P / m
        A[wheel, tyre] -= p["tyre_stiffness"] / m
        G[wheel, i] = -1 / m
        for j in range(2):  # the body feels -P + u at axle i
            A[rows[j][3]] -= mobility[i][j] * P
            G[rows[j][3], i] = mobility[i][j]
    A[FRONT_Z, FRONT_BODY_VEL], A[FRONT_Z, FRONT_WHEEL_VEL], A[FRONT_Z, FRONT_Z] = C_f, -C_f, K_f
    A[REAR_Z, REAR_BODY_VEL], A[REAR_Z, REAR_WHEEL_VEL], A[REAR_Z, REAR_Z] = C_r, -C_r, K_r
    return A, G, D


def heave_pitch(d, front, rear):
    """Heave at the centre of gravity and pitch from body quantities above the axles."""
    a, b = d["front"]["cg_distance"], d["rear"]["cg_distance"]
    return (b * front + a * rear) / (a + b), (front - rear) / (a + b)


# --- Preview LQR (§3) ----------------------------------------------------------------------

def preview_lqr(d, A, G):
    """Stabilizing CARE solution, gains and preview horizons of the preview LQR, with the body
    accelerations a = Ca x + Da u weighted through the cross term (docs/method.md §3)."""
    w = d["weights"]
    Q = np.zeros((N_STATES, N_STATES))
    Q[FRONT_TYRE, FRONT_TYRE] = w["front"]["tyre_deflection"]
    Q[FRONT_STROKE, FRONT_STROKE] = w["front"]["suspension_stroke"]
    Q[REAR_TYRE, REAR_TYRE] = w["rear"]["tyre_deflection"]
    Q[REAR_STROKE, REAR_STROKE] = w["rear"]["suspension_stroke"]
    R = np.diag([w["front"]["control_force"], w["rear"]["control_force"]])
    Ca = np.array(heave_pitch(d, A[FRONT_BODY_VEL], A[REAR_BODY_VEL]))
    Da = np.array(heave_pitch(d, G[FRONT_BODY_VEL], G[REAR_BODY_VEL]))
    W = np.diag([w["body"]["heave_acceleration"], w["body"]["pitch_acceleration"]])
    Q = Q + Ca.T @ W @ Ca
    R = R + Da.T @ W @ Da
    M = Ca.T @ W @ Da
    S = scipy.linalg.solve_continuous_are(A, G, Q, R, s=M)
    S = 0.5 * (S + S.T)
    preview_input = np.linalg.solve(R, G.T)  # R^-1 G'
    feedback = np.linalg.solve(R, G.T @ S + M.T)  # K
    T1 = d["preview_distance"] / d["speed"]
    T2 = T1 + (d["front"]["cg_distance"] + d["rear"]["cg_distance"]) / d["speed"]
    return {"S": S, "Q": Q, "R": R, "feedback": feedback, "preview_input": preview_input,
            "N": G @ preview_input, "Ac": A - G @ feedback, "front_horizon": T1,
            "rear_horizon": T2, "rear_previewed": d["wheelbase_preview"]}


def output_matrices(d, gains):
    """o = Ox x + Or r for the 12 outputs."""
    Ox = np.zeros((12, N_STATES))
    Or = np.zeros((12, N_STATES))
    for o, s in ((O_FRONT_TYRE, FRONT_TYRE), (O_REAR_TYRE, REAR_TYRE),
                 (O_FRONT_STROKE, FRONT_STROKE), (O_REAR_STROKE, REAR_STROKE),
                 (O_FRONT_Z, FRONT_Z), (O_REAR_Z, REAR_Z)):
        Ox[o, s] = 1.0
    Ox[O_FRONT_VEL, FRONT_BODY_VEL], Ox[O_FRONT_VEL, FRONT_WHEEL_VEL] = 1.0, -1.0
    Ox[O_REAR_VEL, REAR_BODY_VEL], Ox[O_REAR_VEL, REAR_WHEEL_VEL] = 1.0, -1.0
    Ox[O_FRONT_FORCE:O_REAR_FORCE + 1] = -gains["feedback"]
    Or[O_FRONT_FORCE:O_REAR_FORCE + 1] = -gains["preview_input"]
    # Body accelerations are rows of x' = Ac x - N r.
    Ac, N = gains["Ac"], gains["N"]
    Ox[O_HEAVE], Ox[O_PITCH] = heave_pitch(d, Ac[FRONT_BODY_VEL], Ac[REAR_BODY_VEL])
    Or[O_HEAVE], Or[O_PITCH] = heave_pitch(d, -N[FRONT_BODY_VEL], -N[REAR_BODY_VEL])
    return Ox, Or


# --- Response by the spectral decomposition (§4) -------------------------------------------

def _exp_divided_difference(a, b, tau):
    """integral_0^tau e^{a s} e^{b (tau - s)} ds elementwise, Re a, Re b <= 0, via expm1 so that
    a = b (a conjugate pair against itself) is exact."""
    swap = a.real < b.real
    hi, lo = np.where(swap, b, a), np.where(swap, a, b)  # factor on the slower-decaying one
    y = (lo - hi) * tau
    small = np.abs(y) < 1e-5
    y_safe = np.where(small, 1.0, y)
    phi1 = np.where(small, 1 + y * (0.5 + y * (1 / 6 + y / 24)), np.expm1(y_safe) / y_safe)
    return np.exp(hi * tau) * tau * phi1


def step_response_gramian(Ac, N, S, hits, Ox, Or):
    """integral_0^inf o o' dt for a unit road step, o = Ox x + Or r.

    `hits`: (time, jump d_i, previewed) per wheel. x' = Ac x - N r with
    r(t) = sum over previewed wheels not yet hit of e^{Ac' (T_i - t)} S d_i, x jumps by d_i at
    T_i. On each interval between hits the modal state is a sum of e^{lambda (t - t_a)} and
    e^{lambda (t_b - t)} terms, both decaying (no anti-stable propagation of r); after the
    last hit a Lyapunov solve gives the tail.
    """
    lam, V = scipy.linalg.eig(Ac)
    if not np.all(lam.real < 0):
        raise ArithmeticError("closed loop not stable")
    U = np.linalg.inv(V)
    # Modal form: q = U x, r = U' p with p_m(t) = sum_i e^{lambda_m (T_i - t)} beta_im.
    Y = (U @ N @ U.T) / (lam[:, None] + lam[None, :])  # particular solution q = Y p
    OxV = Ox @ V
    OrU = Or @ U.T
    hits = sorted(hits, key=lambda h: h[0])
    beta = [V.T @ (S @ d) if previewed else None for _, d, previewed in hits]
    lam_bar = lam.conj()
    gram = np.zeros((Ox.shape[0], Ox.shape[0]), complex)
    q = np.zeros(Ac.shape[0], complex)
    t_a = 0.0
    for i, (t_b, d, _) in enumerate(hits):
        tau = t_b - t_a
        if tau > 0:
            pb = np.zeros_like(q)
            for j in range(i, len(hits)):
                if beta[j] is not None:
                    pb += np.exp(lam * (hits[j][0] - t_b)) * beta[j]
            e_tau = np.exp(lam * tau)
            X = Y * pb[None, :]
            c = q - X @ e_tau
            # o(s) = F e^{Lambda s} 1 + B e^{Lambda (tau - s)} 1 on s in [0, tau].
            F = OxV * c[None, :]
            B = OxV @ X + OrU * pb[None, :]
            Wff = _exp_divided_difference(lam[:, None] + lam_bar[None, :], np.zeros(1), tau)
            Wfb = _exp_divided_difference(lam[:, None], lam_bar[None, :], tau)
            cross = F @ Wfb @ B.conj().T
            gram += F @ Wff @ F.conj().T + B @ Wff @ B.conj().T + cross + cross.conj().T
            q = e_tau * c + X.sum(axis=1)
        q = q + U @ d
        t_a = t_b
    x_tail = (V @ q).real
    P_tail = scipy.linalg.solve_continuous_lyapunov(Ac, -np.outer(x_tail, x_tail))
    out = gram.real + Ox @ P_tail @ Ox.T
    return 0.5 * (out + out.T)


def road_hits(gains, D):
    return [(gains["front_horizon"], D[:, 0], gains["front_horizon"] > 0),
            (gains["rear_horizon"], D[:, 1], gains["rear_previewed"])]


# --- Equivalent linearization (§2) ---------------------------------------------------------

def linearize_bouc_wen(p, sigma_v, sigma_z, rho):
    """C = E[dg/dv], K = E[dg/dz] over Gaussian (v, z), eqs. (13)-(18) with the §2 corrections."""
    A, beta, gamma, n = p["A"], p["beta"], p["gamma"], p["n"]
    rho = min(max(rho, -1.0), 1.0)
    if n == 1.0:
        c = math.sqrt(2 / math.pi)
        return A - c * (gamma * rho * sigma_z + beta * sigma_z), -c * (gamma + beta * rho) * sigma_v
    gamma_a = math.gamma((n + 2) / 2) * 2 ** (n / 2) / math.pi
    gamma_b = math.gamma((n + 1) / 2) * 2 ** (n / 2) / math.sqrt(math.pi)
    # F_s = integral_l^{pi/2} sin^n, l = atan2(sqrt(1 - rho^2), rho), odd in rho.
    a = (n + 1) / 2
    Fs = math.copysign(scipy.special.beta(a, 0.5) * scipy.special.betainc(0.5, a, rho * rho), rho)
    g1 = sigma_z ** n * gamma_a * Fs
    g2 = sigma_z ** n * gamma_b
    g3 = n * sigma_v * sigma_z ** (n - 1) * gamma_a * (
        (2 / n) * (1 - rho * rho) ** ((n + 1) / 2) + rho * Fs)
    g4 = n * rho * sigma_v * sigma_z ** (n - 1) * gamma_b
    return A - gamma * g1 - beta * g2, -gamma * g3 - beta * g4


def _stroke_statistics(P, v, z):
    sv, sz = math.sqrt(max(P[v, v], 0.0)), math.sqrt(max(P[z, z], 0.0))
    return sv, sz, (P[v, z] / (sv * sz) if sv * sz > 0 else 0.0)


# --- The fixed point (§5) ------------------------------------------------------------------

def response_at(d, x):
    """Controller and 12 x 12 output covariance of the equivalent linear model at x."""
    A, G, D = linear_half_car(d, *x)
    gains = preview_lqr(d, A, G)
    Ox, Or = output_matrices(d, gains)
    gram = step_response_gramian(gains["Ac"], gains["N"], gains["S"], road_hits(gains, D), Ox, Or)
    return gains, D, 2 * math.pi * d["roughness"] * d["speed"] * gram


def fixed_point_map(d, x):
    """G(x) and the physical-scale change max(|dC| s_v, |dK| s_z) / (|C| s_v + |K| s_z) of §5."""
    gains, D, P = response_at(d, x)
    nxt = np.empty(4)
    change = 0.0
    for axle, (side, v, z) in enumerate((("front", O_FRONT_VEL, O_FRONT_Z),
                                         ("rear", O_REAR_VEL, O_REAR_Z))):
        sv, sz, rho = _stroke_statistics(P, v, z)
        C, K = linearize_bouc_wen(d[side]["bouc_wen"], sv, sz, rho)
        if sz > 0:  # K floor: at least 1e-6 |C| s_v / s_z below zero
            K = min(K, -RATE_FLOOR * abs(C) * sv / sz)
        nxt[2 * axle], nxt[2 * axle + 1] = C, K
        dC, dK = C - x[2 * axle], K - x[2 * axle + 1]
        rate = abs(x[2 * axle]) * sv + abs(x[2 * axle + 1]) * sz
        change = max(change, max(abs(dC) * sv, abs(dK) * sz) / rate)
    return nxt, change, gains, D, P


def evaluate(spec):
    """rms outputs, performance index and equivalent coefficients of the converged design."""
    d = read_spec(spec)
    # Start at C = A and a small negative K (K = 0 leaves a mode at zero and no CARE solution).
    bw_f, bw_r = d["front"]["bouc_wen"], d["rear"]["bouc_wen"]
    x = np.array([bw_f["A"], -max(0.1 * bw_f["A"], 1e-3), bw_r["A"], -max(0.1 * bw_r["A"], 1e-3)])
    for iteration in range(1, MAX_ITERATIONS + 1):
        nxt, change, gains, D, P = fixed_point_map(d, x)
        if change <= TOLERANCE:
            break
        if not (nxt[0] > 0 and nxt[2] > 0 and nxt[1] < 0 and nxt[3] < 0):
            raise ArithmeticError(f"iteration {iteration}: left C > 0, K < 0: {nxt}")
        x = nxt
    else:
        raise ArithmeticError(f"no convergence in {MAX_ITERATIONS} iterations (change {change})")
    rms = np.sqrt(np.maximum(np.diag(P), 0.0))
    tree = {"front": {}, "rear": {}, "body": {}}
    for (group, name), value in zip(OUTPUTS, rms):
        tree[group][name] = float(value)
    w = d["weights"]
    performance = (w["front"]["tyre_deflection"] * P[O_FRONT_TYRE, O_FRONT_TYRE]
                   + w["front"]["suspension_stroke"] * P[O_FRONT_STROKE, O_FRONT_STROKE]
                   + w["rear"]["tyre_deflection"] * P[O_REAR_TYRE, O_REAR_TYRE]
                   + w["rear"]["suspension_stroke"] * P[O_REAR_STROKE, O_REAR_STROKE]
                   + w["front"]["control_force"] * P[O_FRONT_FORCE, O_FRONT_FORCE]
                   + w["rear"]["control_force"] * P[O_REAR_FORCE, O_REAR_FORCE]
                   + w["body"]["heave_acceleration"] * P[O_HEAVE, O_HEAVE]
                   + w["body"]["pitch_acceleration"] * P[O_PITCH, O_PITCH])
    return {"rms": tree, "performance_index": float(performance),
            "linearization": {"iterations": iteration, "residual": change,
                              "front": {"C_eq": float(x[0]), "K_eq": float(x[1])},
                              "rear": {"C_eq": float(x[2]), "K_eq": float(x[3])}},
            "_design": d, "_gains": gains, "_D": D, "_covariance": P}


# --- Ride measures (§10): ISO 2631-1 weighted body accelerations ---------------------------

def _second_order_section(b2, b1, b0, a1, a0):
    """(b2 s^2 + b1 s + b0) / (s^2 + a1 s + a0), states scaled by sqrt(a0) for balance."""
    w0 = math.sqrt(a0)
    return (np.array([[0.0, w0], [-w0, -a1]]), np.array([0.0, 1.0]),
            np.array([(b0 - b2 * a0) / w0, b1 - b2 * a1]), b2)


def _series(first, second):
    A1, B1, C1, D1 = first
    A2, B2, C2, D2 = second
    m1, m2 = len(B1), len(B2)
    A = np.zeros((m1 + m2, m1 + m2))
    A[:m1, :m1], A[m1:, m1:], A[m1:, :m1] = A1, A2, np.outer(B2, C1)
    return A, np.concatenate([B1, B2 * D1]), np.concatenate([D2 * C1, C2]), D2 * D1


def iso2631_filter(vertical):
    """Wk (vertical) or We (rotational) as a state-space filter: Hh Hl Ht (Hs)."""
    two_pi, q = 2 * math.pi, 1 / math.sqrt(2)
    f3 = f4 = 12.5 if vertical else 1.0
    q4 = 0.63
    w1, w2, w3, w4 = two_pi * 0.4, two_pi * 100.0, two_pi * f3, two_pi * f4
    f = _series(_second_order_section(1, 0, 0, w1 / q, w1 * w1),
                _second_order_section(0, 0, w2 * w2, w2 / q, w2 * w2))
    f = _series(f, _second_order_section(0, w4 * w4 / w3, w4 * w4, w4 / q4, w4 * w4))
    if vertical:
        w5, w6 = two_pi * 2.37, two_pi * 3.35
        f = _series(f, _second_order_section(1, w5 / 0.91, w5 * w5, w6 / 0.91, w6 * w6))
    return f


def weighted_body_accelerations(result):
    """rms Wk heave, We pitch and the total value at the centre of gravity: the closed loop
    with the three filters appended (block lower triangular, so the preview signal keeps its
    form) through the same spectral route."""
    d, gains, D = result["_design"], result["_gains"], result["_D"]
    Ox, Or = output_matrices(d, gains)
    rows = [O_HEAVE, O_PITCH, O_PITCH]
    filters = [iso2631_filter(True), iso2631_filter(True), iso2631_filter(False)]
    n = N_STATES + sum(len(f[1]) for f in filters)
    Aa, Na, Sa = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
    Aa[:N_STATES, :N_STATES] = gains["Ac"]
    Na[:N_STATES, :N_STATES] = gains["N"]
    Sa[:N_STATES, :N_STATES] = gains["S"]
    Oa = np.zeros((3, n))
    start = N_STATES
    for k, (row, (Af, Bf, Cf, Df)) in enumerate(zip(rows, filters)):
        m = len(Bf)
        sl = slice(start, start + m)
        Aa[sl, sl] = Af
        Aa[sl, :N_STATES] = np.outer(Bf, Ox[row])
        Na[sl, :N_STATES] = -np.outer(Bf, Or[row])
        Oa[k, sl] = Cf
        Oa[k, :N_STATES] = Df * Ox[row]
        start += m
    pad = lambda v: np.concatenate([v, np.zeros(n - N_STATES)])
    hits = [(t, pad(dj), prev) for t, dj, prev in road_hits(gains, D)]
    Or_a = np.zeros((3, n))
    for k, row in enumerate(rows):
        Or_a[k, :N_STATES] = filters[k][3] * Or[row]
    W = 2 * math.pi * d["roughness"] * d["speed"] * step_response_gramian(Aa, Na, Sa, hits, Oa, Or_a)
    heave_w, pitch_wk, pitch_we = np.sqrt(np.maximum(np.diag(W), 0.0))
    return {"heave_acceleration_weighted": float(heave_w),
            "pitch_acceleration_weighted": float(pitch_we),
            "total_value": float(math.hypot(heave_w, PITCH_FACTOR * pitch_we))}


def public_result(result, ride=True):
    """The JSON-serializable part of evaluate()'s result, with the ride measures added."""
    out = copy.deepcopy({k: v for k, v in result.items() if not k.startswith("_")})
    if ride:
        measures = weighted_body_accelerations(result)
        out["rms"]["body"]["heave_acceleration_weighted"] = measures["heave_acceleration_weighted"]
        out["rms"]["body"]["pitch_acceleration_weighted"] = measures["pitch_acceleration_weighted"]
        out["comfort"] = {"cg": {"total_value": measures["total_value"]}}
    return out


def _leaves(tree, prefix=""):
    for key, value in tree.items():
        if isinstance(value, dict):
            yield from _leaves(value, f"{prefix}/{key}")
        elif isinstance(value, float):
            yield f"{prefix}/{key}", value


def compare(out, cxx):
    """(pointer, reference, C++, relative difference) for every value both results have."""
    rows = []
    for pointer, value in _leaves(out):
        node = cxx
        for key in pointer.strip("/").split("/"):
            node = node.get(key) if isinstance(node, dict) else None
        if isinstance(node, (int, float)) and not isinstance(node, bool):
            rows.append((pointer, value, float(node), abs(value - node) / max(abs(node), 1e-300)))
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("spec", nargs="?", default=str(DEFAULT_SPEC))
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--time", type=int, metavar="N", help="median wall time of N calls [us]")
    parser.add_argument("--compare", metavar="CXX_JSON", help="`halfcar evaluate` output to check")
    args = parser.parse_args()
    spec = json.loads(pathlib.Path(args.spec).read_text())
    try:
        result = evaluate(spec)
    except UnsupportedSpec as e:
        sys.exit(f"scipy_evaluate: unsupported spec {args.spec}: {e}")
    if args.time:
        times = []
        for _ in range(args.time):
            start = time.perf_counter()
            evaluate(spec)
            times.append((time.perf_counter() - start) * 1e6)
        print(f"evaluate median {statistics.median(times):.1f} us over {args.time} calls "
              f"({result['linearization']['iterations']} fixed-point iterations)")
        return
    out = public_result(result)
    if args.compare:
        values = dict(out, linearization={side: out["linearization"][side]
                                          for side in ("front", "rear")})  # not the counters
        rows = compare(values, json.loads(pathlib.Path(args.compare).read_text()))
        for pointer, value, other, rel in rows:
            print(f"{pointer:42s} {value:18.12g} {other:18.12g} {rel:9.2e}")
        worst = max(rows, key=lambda r: r[3])
        print(f"worst relative difference {worst[3]:.2e} ({worst[0]}) over {len(rows)} values")
        return
    if args.json:
        print(json.dumps(out, indent=2))
        return
    for group in ("front", "rear", "body"):
        for name, value in out["rms"][group].items():
            print(f"rms {group}.{name:28s} {value:.10g}")
    print(f"performance_index {'':25s} {out['performance_index']:.10g}")
    for side in ("front", "rear"):
        lin = out["linearization"][side]
        print(f"{side:5s} C_eq {lin['C_eq']:.10g}  K_eq {lin['K_eq']:.10g}")
    print(f"comfort cg total_value {out['comfort']['cg']['total_value']:.10g}")
    print(f"iterations {out['linearization']['iterations']}, "
          f"residual {out['linearization']['residual']:.3g}")


if __name__ == "__main__":
    main()
