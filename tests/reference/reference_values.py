#!/usr/bin/python3
"""Where the numbers written into the tests come from.

Every expected value a test states as a literal (rather than computing it from a closed form
in the test) is printed here by an independent route, the literal exactly as the test writes
it, next to the test file that holds it:

  whole chain of the seed vehicle  bench/reference/scipy_evaluate.py: the method in plain SciPy
                                   (solve_continuous_are, solve_continuous_lyapunov, plain
                                   fixed-point iteration), rounded to the digits the tests keep;
  ISO 2631-1 weightings            the standard's Annex A band-limiting, transition and step
                                   factors evaluated at s = i 2 pi f, to its table's 3 digits;
  normal tails, t quantiles        scipy.stats.norm, scipy.stats.t;
  the Dottie number                scipy.optimize.brentq on cos(x) - x;
  the example spring               scripts/make_fit_data.sh, which made data/fit/ with it.

Usage: /usr/bin/python3 tests/reference/reference_values.py [--check]
  without options  prints "file<TAB>literal<TAB>what" for every value;
  --check          fails (exit 1) naming every literal that its test file no longer holds
                   (ctest runs this: a value changed in a test must change here first).
"""
import argparse
import json
import math
import pathlib
import re
import sys

import scipy.optimize
import scipy.stats

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "bench" / "reference"))
import scipy_evaluate  # noqa: E402


def significant(x, digits):
    """x to `digits` significant digits, as the tests write it (trailing zeros kept)."""
    exponent = math.floor(math.log10(abs(x)))
    decimals = max(digits - 1 - exponent, 0)
    return f"{x:.{decimals}f}"


def seed_vehicle_chain():
    spec = json.loads((ROOT / "studies" / "seed_vehicle.json").read_text())
    r = scipy_evaluate.evaluate(spec)
    rms, lin = r["rms"], r["linearization"]
    test = "tests/solver/statistical_linearization_test.cc"
    rows = [
        (test, significant(1e3 * rms["front"]["tyre_deflection"], 5), "front tyre deflection [mm]"),
        (test, significant(1e3 * rms["rear"]["tyre_deflection"], 5), "rear tyre deflection [mm]"),
        (test, significant(1e3 * rms["front"]["suspension_stroke"], 5), "front stroke [mm]"),
        (test, significant(1e3 * rms["rear"]["suspension_stroke"], 5), "rear stroke [mm]"),
        (test, significant(rms["front"]["control_force"], 5), "front control force [N]"),
        (test, significant(rms["rear"]["control_force"], 5), "rear control force [N]"),
        (test, significant(rms["body"]["heave_acceleration"], 5), "heave acceleration [m/s^2]"),
        (test, significant(lin["front"]["C_eq"], 6), "front C_eq"),
        (test, significant(lin["front"]["K_eq"], 5), "front K_eq [1/s]"),
        ("tests/study/study_runner_test.cc",
         significant(1e3 * rms["front"]["suspension_stroke"], 5) + "e-3", "front stroke [m]"),
        ("tests/install/run_consumer.sh",
         significant(1e3 * rms["front"]["tyre_deflection"], 5) + "e-3", "front tyre deflection [m]"),
    ]
    return rows


def iso2631(weighting, f):
    """|W(i 2 pi f)| from ISO 2631-1:1997 Annex A (Table A.1 parameters)."""
    s = 2j * math.pi * f
    params = {"Wk": (0.4, 100, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91),
              "We": (0.4, 100, 1.0, 1.0, 0.63, None, None, None, None)}[weighting]
    f1, f2, f3, f4, q4, f5, q5, f6, q6 = params
    w1, w2, w3, w4 = (2 * math.pi * x for x in (f1, f2, f3, f4))
    high = 1 / (1 + math.sqrt(2) * w1 / s + (w1 / s) ** 2)
    low = 1 / (1 + math.sqrt(2) * s / w2 + (s / w2) ** 2)
    transition = (1 + s / w3) / (1 + s / (q4 * w4) + (s / w4) ** 2)
    step = 1.0
    if f5 is not None:
        w5, w6 = 2 * math.pi * f5, 2 * math.pi * f6
        step = (1 + s / (q5 * w5) + (s / w5) ** 2) / (1 + s / (q6 * w6) + (s / w6) ** 2) * (w5 / w6) ** 2
    return abs(high * low * transition * step)


def iso_tables():
    test = "tests/response/iso2631_weighting_test.cc"
    rows = [(test, f"{{{f:g}, {iso2631('Wk', f):.3f}}}", f"|Wk| at {f:g} Hz")
            for f in (0.5, 1, 2, 4, 6.3, 12.5, 31.5, 80)]
    rows.append((test, f"{iso2631('We', 1.0):.3f}", "|We| at 1 Hz"))
    return rows


def statistics():
    tails = "tests/response/ride_metrics_test.cc"
    quantiles = "tests/simulation/rms_statistics_test.cc"
    return [
        (tails, f"{scipy.stats.norm.cdf(-2.0):.15g}", "Phi(-2)"),
        (tails, f"{scipy.stats.norm.cdf(-3.0):.14g}", "Phi(-3)"),
        (quantiles, f"{scipy.stats.t.ppf(0.975, 9):.6f}", "t quantile 0.975, 9 dof"),
        (quantiles, f"{scipy.stats.t.ppf(0.995, 20):.6f}", "t quantile 0.995, 20 dof"),
        (quantiles, f"{scipy.stats.norm.ppf(0.975):.9f}", "normal quantile 0.975"),
    ]


def dottie():
    x = scipy.optimize.brentq(lambda x: math.cos(x) - x, 0.0, 1.0, xtol=1e-17, rtol=8.9e-16)
    return [("tests/numerics/anderson_test.cc", repr(x), "the root of cos(x) = x")]


def example_spring():
    """The spring scripts/make_fit_data.sh made data/fit/ with, read from that script."""
    text = (ROOT / "scripts" / "make_fit_data.sh").read_text()
    spring = dict(re.findall(r"--(stiffness|alpha|damping|A|beta|gamma|n|force-offset) (\S+)", text))
    test = "tests/cli/from_fit_cli_test.cc"
    return [(test, f"{{\"{key.replace('-', '_')}\", {value}}}", f"example spring {key}")
            for key, value in spring.items()]


def all_rows():
    return seed_vehicle_chain() + iso_tables() + statistics() + dottie() + example_spring()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true",
                        help="fail naming every literal its test file does not hold")
    args = parser.parse_args()
    rows = all_rows()
    if not args.check:
        for file, literal, what in rows:
            print(f"{file}\t{literal}\t{what}")
        return 0
    missing = [(file, literal, what) for file, literal, what in rows
               if literal not in (ROOT / file).read_text()]
    for file, literal, what in missing:
        print(f"{file}: does not hold {literal} ({what}, printed by this script)")
    print(f"{len(rows) - len(missing)} of {len(rows)} reference values are their script's output")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
