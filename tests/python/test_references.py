"""The plain SciPy and NumPy references of bench/reference/ against the C++: the speed ratios
bench/reference_speed.py reports are only meaningful if both compute the same thing, and the
references are an independent route to the same numbers (library Riccati and Lyapunov solvers,
plain fixed-point iteration; exact line sums and NumPy RK4)."""
import json
import math
import sys

import numpy as np

from conftest import SOURCE_DIR, STUDIES

sys.path.insert(0, str(SOURCE_DIR / "bench" / "reference"))
import numpy_rk4_monte_carlo  # noqa: E402
import scipy_evaluate  # noqa: E402


def test_scipy_reference_reproduces_evaluate(cli):
    spec_file = STUDIES / "seed_vehicle.json"
    spec = json.loads(spec_file.read_text())
    cxx = cli.json("evaluate", str(spec_file))
    ours = scipy_evaluate.public_result(scipy_evaluate.evaluate(spec))
    ours = dict(ours, linearization={s: ours["linearization"][s] for s in ("front", "rear")})
    rows = scipy_evaluate.compare(ours, cxx)
    assert len(rows) >= 16
    pointers = {r[0] for r in rows}
    assert "/rms/front/tyre_deflection" in pointers and "/performance_index" in pointers
    for pointer, value, other, rel in rows:
        # The fixed point is converged to 1e-10 on the physical scale in both.
        assert rel < 1e-9, (pointer, value, other)


def test_numpy_reference_agrees_with_simulate_within_sampling_error(cli, tmp_path):
    spec = json.loads((STUDIES / "seed_vehicle.json").read_text())
    spec["monte_carlo"] = {"realizations": 24, "duration": 15, "transient": 5, "seed": 3}
    spec_file = tmp_path / "spec.json"
    spec_file.write_text(json.dumps(spec))
    out = tmp_path / "mc.json"
    code, _, err = cli.run("simulate", str(spec_file), "-o", str(out), "--quiet", "--threads", "2")
    assert code == 0, err
    cxx = json.loads(out.read_text())
    result = scipy_evaluate.evaluate(spec)
    mc = numpy_rk4_monte_carlo.monte_carlo_settings(spec)
    ms = numpy_rk4_monte_carlo.simulate(result, mc, np.random.default_rng(11))
    ref = numpy_rk4_monte_carlo.pool_rms(ms)
    assert len(scipy_evaluate.OUTPUTS) == 12
    for k, (group, name) in enumerate(scipy_evaluate.OUTPUTS):
        value = cxx["rms"][group][name]
        se = math.hypot(cxx["rms_stderr"][group][name], ref["stderr"][k])
        # 24 outputs at 4.5 standard errors: a false alarm about once in 10^4 runs.
        assert abs(value - ref["rms"][k]) < 4.5 * se, (group, name, value, ref["rms"][k], se)


def test_scipy_reference_reproduces_the_acceleration_weighted_controller(cli, tmp_path):
    # The cross-term CARE by SciPy's solve_continuous_are(A, B, Q, R, s=M) against the C++
    # routes, which fold the cross term into a standard CARE (docs/method.md §3): the gain K and
    # every output of the converged design, on weights that move the controller well away from
    # the paper's (the heave weight alone lowers the rms heave acceleration from 0.93 to
    # 0.26 m/s^2).
    spec = json.loads((STUDIES / "seed_vehicle.json").read_text())
    spec["control"]["weights"]["body"] = {"heave_acceleration": 3e-2, "pitch_acceleration": 1e-2}
    spec_file = tmp_path / "spec.json"
    spec_file.write_text(json.dumps(spec))
    cxx = cli.json("evaluate", str(spec_file))
    result = scipy_evaluate.evaluate(spec)
    ours = scipy_evaluate.public_result(result)
    ours = dict(ours, linearization={s: ours["linearization"][s] for s in ("front", "rear")})
    rows = scipy_evaluate.compare(ours, cxx)
    assert len(rows) >= 16
    for pointer, value, other, rel in rows:
        assert rel < 1e-9, (pointer, value, other)
    K = np.array(cxx["controller"]["feedback_gain"])
    K_ref = result["_gains"]["feedback"]
    assert np.max(np.abs(K - K_ref)) < 1e-8 * np.max(np.abs(K_ref))
    # Not the paper's controller: the same design without the body weights has another gain.
    plain = scipy_evaluate.evaluate(json.loads((STUDIES / "seed_vehicle.json").read_text()))
    assert np.max(np.abs(plain["_gains"]["feedback"] - K_ref)) > 1e-2 * np.max(np.abs(K_ref))
