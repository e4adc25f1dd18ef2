"""The optimal passive front damper by scipy.optimize.minimize over halfcar.evaluate.

With linear springs (alpha = 1), a passive controller and the pitch inertia I = M a b, the
front axle is a quarter car whose mean-square tyre deflection has a closed form,
q / (2 c) (A + B c^2) with q = 2 pi c_road V (docs/method.md section 6): minimal at
c* = sqrt(A / B). Minimizing the rms that evaluate returns must find it.

Run: PYTHONPATH=build/python /usr/bin/python3 examples/optimal_damping.py
"""
import math
import pathlib

import scipy.optimize

import halfcar

SEED = pathlib.Path(__file__).resolve().parents[1] / "studies" / "seed_vehicle.json"


def quarter_car_spec():
    spec = halfcar.load_spec(SEED)
    for axle in ("front", "rear"):
        spec["vehicle"][axle]["alpha"] = 1.0  # linear springs: no hysteresis
    v = spec["vehicle"]
    v["pitch_inertia"] = v["sprung_mass"] * v["front"]["cg_distance"] * v["rear"]["cg_distance"]
    spec["control"] = {"law": "passive"}
    return spec


def closed_form_damping(spec):
    v, front = spec["vehicle"], spec["vehicle"]["front"]
    a, b = front["cg_distance"], v["rear"]["cg_distance"]
    ms = v["sprung_mass"] * b / (a + b)  # sprung mass on the front axle
    mu, kt, ks = front["unsprung_mass"], front["tyre_stiffness"], front["stiffness"]
    M = ms + mu
    A = mu + ks**2 * M**3 / (kt**2 * ms**2) - 2 * ks * mu * M / (kt * ms)
    B = M**2 / (kt * ms**2)
    return math.sqrt(A / B)


def optimal_front_damping():
    """(damping found, closed-form damping, scipy's OptimizeResult)."""
    spec = quarter_car_spec()

    def tyre_deflection_mm2(x):
        spec["vehicle"]["front"]["damping"] = math.exp(x[0])  # log scale: c > 0
        return (1e3 * halfcar.evaluate(spec)["rms"]["front"]["tyre_deflection"]) ** 2

    result = scipy.optimize.minimize(tyre_deflection_mm2, x0=[math.log(1000.0)],
                                     method="Nelder-Mead",
                                     options={"xatol": 1e-7, "fatol": 1e-12})
    return math.exp(result.x[0]), closed_form_damping(spec), result


if __name__ == "__main__":
    found, closed_form, result = optimal_front_damping()
    print(f"scipy: c = {found:.2f} N s/m after {result.nfev} evaluations; "
          f"closed form: c* = {closed_form:.2f} N s/m ({found / closed_form - 1:+.1e})")
