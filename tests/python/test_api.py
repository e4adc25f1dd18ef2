"""evaluate, simulate, fit and load_spec against the CLI: the same documents, bit for bit."""
import copy
import json
import math
import os
import pathlib
import xml.etree.ElementTree

import numpy as np
import pytest

import halfcar
from conftest import RESULTS, STUDIES, assert_same, write_json

SEED = STUDIES / "seed_vehicle.json"

# Designs shipped with the studies: the seed vehicle and the best designs the studies found.
SHIPPED_DESIGNS = [SEED] + sorted(RESULTS.glob("*/best_design.json"))


@pytest.mark.parametrize("spec", SHIPPED_DESIGNS, ids=lambda p: p.parent.name + "/" + p.name)
def test_evaluate_is_the_cli_document(cli, spec):
    expected = cli.json("evaluate", spec)
    assert_same(halfcar.evaluate(spec), expected)
    assert_same(halfcar.evaluate(str(spec)), expected)
    assert_same(halfcar.evaluate(json.loads(spec.read_text())), expected)


def test_evaluate_of_every_study_design_is_the_cli_document(cli, tmp_path):
    for study in sorted(STUDIES.glob("*.json")):
        document = halfcar.load_spec(study)
        if "study" not in document:
            continue
        design = {k: document[k] for k in ("vehicle", "road", "control", "linearization")
                  if k in document}
        expected = cli.json("evaluate", write_json(tmp_path / (study.stem + ".json"), design))
        assert_same(halfcar.evaluate(design), expected)


def test_passive_design_has_no_performance_index(cli, tmp_path):
    spec = json.loads(SEED.read_text())
    spec["control"] = {"law": "passive"}
    result = halfcar.evaluate(spec)
    assert "performance_index" not in result
    assert_same(result, cli.json("evaluate", write_json(tmp_path / "passive.json", spec)))


GRADIENT_CASES = {
    "one": ["/vehicle/front/damping"],
    "several": ["/road/speed", "/vehicle/rear/bouc_wen/gamma", "/control/preview_distance",
                "/road/speed"],
    "all": "all",
}


@pytest.mark.parametrize("case", GRADIENT_CASES, ids=str)
def test_gradient_is_the_cli_block(cli, case):
    pointers = GRADIENT_CASES[case]
    flags = [a for p in ([pointers] if isinstance(pointers, str) else pointers)
             for a in ("--gradient", p)]
    expected = cli.json("evaluate", SEED, *flags)
    result = halfcar.evaluate(SEED, gradient=pointers)
    assert_same(result, expected)
    assert list(result) == list(expected)
    assert "gradient" in result and "gradient" not in halfcar.evaluate(SEED)
    # The same numbers with and without the gradient.
    assert_same({k: v for k, v in result.items() if k != "gradient"}, halfcar.evaluate(SEED))


def test_gradient_of_a_passive_design_is_the_cli_block(cli, tmp_path):
    spec = json.loads(SEED.read_text())
    spec["control"] = {"law": "passive"}
    file = write_json(tmp_path / "passive.json", spec)
    result = halfcar.evaluate(spec, gradient="all")
    assert_same(result, cli.json("evaluate", file, "--gradient", "all"))
    assert "/performance_index" not in result["gradient"]
    assert not any(p.startswith("/control/weights") for p in
                   result["gradient"]["/rms/body/heave_acceleration"])


def test_gradient_agrees_with_finite_differences():
    # Richardson-extrapolated central differences of the solver converged to 1e-12; the
    # elasticities (dy/dp) p / y agree to 1e-6 (tests/solver/sensitivity_test.cc).
    spec = json.loads(SEED.read_text())
    spec["linearization"] = {"tolerance": 1e-12, "max_iterations": 1000}
    fields = ["/vehicle/front/damping", "/road/speed", "/control/preview_distance",
              "/vehicle/rear/bouc_wen/gamma"]
    result = halfcar.evaluate(spec, gradient=fields)
    outputs = list(result["gradient"])
    assert "/rms/front/tyre_deflection" in outputs and "/performance_index" in outputs

    def value(document, pointer):
        for key in pointer.strip("/").split("/"):
            document = document[key]
        return document

    def at(field, x):
        moved = copy.deepcopy(spec)
        *parents, last = field.strip("/").split("/")
        value(moved, "/" + "/".join(parents))[last] = x
        r = halfcar.evaluate(moved)
        return np.array([value(r, o) for o in outputs])

    y = np.array([value(result, o) for o in outputs])
    for field in fields:
        x = value(spec, field)
        h = 1e-3 * abs(x)
        d_h = (at(field, x + h) - at(field, x - h)) / (2 * h)
        d_h2 = (at(field, x + h / 2) - at(field, x - h / 2)) / h
        fd = (4 * d_h2 - d_h) / 3
        exact = np.array([result["gradient"][o][field] for o in outputs])
        scale = abs(x) / np.where(y != 0, np.abs(y), 1.0)
        worst = np.max(np.abs((exact - fd) * scale))
        assert worst < 1e-6, f"{field}: elasticities differ by {worst:.2e}"


@pytest.mark.parametrize("pointer,passive", [("/vehicle/front/dampng", False),
                                              ("vehicle/front/damping", False),
                                              ("/control/weights/front/tyre_deflection", True)])
def test_gradient_bad_pointer_is_a_spec_error_at_that_pointer(cli, tmp_path, pointer, passive):
    spec = json.loads(SEED.read_text())
    if passive:
        spec["control"] = {"law": "passive"}
    file = write_json(tmp_path / "spec.json", spec)
    code, message = cli.error("evaluate", file, "--gradient", "/road/speed", "--gradient",
                              pointer)
    assert code == 2 and message.startswith(f'--gradient: "{pointer}" is not allowed')
    with pytest.raises(halfcar.SpecError) as error:
        halfcar.evaluate(spec, gradient=["/road/speed", pointer])
    assert str(error.value) == message.replace("--gradient: ", "gradient: ", 1)
    assert error.value.path == pointer


def test_gradient_of_a_few_outputs_is_the_full_blocks_rows(cli, tmp_path):
    # The reduced route (the outputs' seeds, then the adjoint) against the forward pass of
    # every output: the same derivatives to round-off, and only the outputs asked for.
    spec = json.loads(SEED.read_text())
    spec["vehicle"]["points"] = [{"name": "driver", "x": 0.3}]
    spec["vehicle"]["front"]["rattle_space"] = 0.03
    file = write_json(tmp_path / "seated.json", spec)
    outputs = ["/comfort/driver/total_value", "/road_holding/front/dynamic_load_coefficient",
               "/working_space/front/exceedance_probability"]
    flags = [a for o in outputs for a in ("--gradient-of", o)]
    expected = cli.json("evaluate", file, "--gradient", "all", *flags)
    result = halfcar.evaluate(spec, gradient="all", gradient_of=outputs)
    assert_same(result, expected)
    assert sorted(result["gradient"]) == sorted(outputs)
    full = halfcar.evaluate(spec, gradient="all")["gradient"]
    for output in outputs:
        row = np.array(list(full[output].values()))
        scale = np.max(np.abs(row))
        assert scale > 0
        for field, derivative in full[output].items():
            assert abs(result["gradient"][output][field] - derivative) <= 1e-9 * scale, (output, field)


@pytest.mark.parametrize("output,fields", [("/comfort/passenger/total_value", ["/road/speed"]),
                                           ("/linearization/iterations", ["/road/speed"]),
                                           ("/comfort/cg/total_value", [])])
def test_gradient_of_a_bad_output_is_a_spec_error(cli, output, fields):
    flags = [a for f in fields for a in ("--gradient", f)]
    code, message = cli.error("evaluate", SEED, *flags, "--gradient-of", output)
    assert code == 2 and message.startswith(f'--gradient-of: "{output}"'), message
    with pytest.raises(halfcar.SpecError) as error:
        halfcar.evaluate(SEED, gradient=fields, gradient_of=output)
    python_message = message.replace("--gradient-of: ", "gradient_of: ", 1).replace("(--gradient)", "(gradient)")
    assert str(error.value) == python_message
    assert error.value.path == output


def test_gradient_takes_strings_only():
    with pytest.raises(TypeError, match="gradient"):
        halfcar.evaluate(SEED, gradient=["/road/speed", 3])
    with pytest.raises(TypeError):
        halfcar.evaluate(SEED, gradient=5)
    # An empty list asks for nothing.
    assert "gradient" not in halfcar.evaluate(SEED, gradient=[])


def test_numpy_numbers_and_tuples_are_json():
    spec = json.loads(SEED.read_text())
    plain = halfcar.evaluate(spec)
    spec["road"]["speed"] = np.float64(20.0)
    spec["vehicle"]["sprung_mass"] = np.int64(730)
    spec["vehicle"]["front"]["bouc_wen"]["n"] = np.array(1)
    assert halfcar.evaluate(spec)["rms"] == plain["rms"]


SHORT_MC = {"realizations": 2, "duration": 6, "transient": 1, "time_step": 0.002,
            "seed": 7, "frequencies": 300, "cutoff_frequency": 50}
TIMING = ("/monte_carlo/wall_time", "/monte_carlo/simulated_seconds_per_wall_second")


def _csv_columns(path):
    lines = pathlib.Path(path).read_text().splitlines()
    header = lines[0].split(",")
    rows = [line.split(",") for line in lines[1:]]
    return {name: [row[i] for row in rows] for i, name in enumerate(header)}


def test_simulate_is_the_cli_document_with_its_histories(cli, tmp_path):
    spec = json.loads(SEED.read_text())
    spec["monte_carlo"] = SHORT_MC
    file = write_json(tmp_path / "mc.json", spec)
    histories = tmp_path / "histories"
    histories.mkdir()
    expected = cli.json("simulate", file, "--quiet", "--histories", histories)
    result = halfcar.simulate(file, histories=True)
    h = result.pop("histories")
    assert_same(result, expected, skip=TIMING)
    assert_same(halfcar.simulate(spec), expected, skip=TIMING)
    # The CSV files hold 9 significant digits of the same numbers.
    for name in ("first_realization", "road_psd"):
        columns = _csv_columns(histories / (name + ".csv"))
        assert list(h[name]) == list(columns)
        for column, texts in columns.items():
            values = h[name][column]
            assert isinstance(values, np.ndarray) and values.dtype == np.float64
            assert [format(v, ".9g") for v in values] == texts, (name, column)
    assert h["first_realization"]["time_s"][-1] == pytest.approx(SHORT_MC["duration"])
    assert h["welch_segment"] > 0


def test_fit_is_the_cli_document(cli, tmp_path):
    spec = STUDIES / "fit_example.json"
    expected = cli.json("fit", spec)
    result = halfcar.fit(spec)
    timing = ("/solver/wall_time_s",)
    # The correlation matrix (Ceres' covariance) can differ in its last bits from one fit to the
    # next in the same process; everything else is exact.
    assert_same(result, expected, skip=timing + ("/correlation/matrix",))
    assert np.allclose(result["correlation"]["matrix"], expected["correlation"]["matrix"],
                       rtol=0, atol=1e-13)
    # A dict with the directory its loop files are relative to; plots on request.
    loaded = json.loads(spec.read_text())
    plotted = halfcar.fit(loaded, base_dir=STUDIES, plot_dir=tmp_path)
    plots = tuple(f"/loops/{i}/plot" for i in range(3))
    assert_same(plotted, expected, skip=timing + plots + ("/warnings", "/correlation/matrix"))
    for i in range(3):
        svg = tmp_path / f"fit_loop{i + 1}.svg"
        assert plotted["loops"][i]["plot"] == str(svg)
        root = xml.etree.ElementTree.parse(svg).getroot()  # a whole, well-formed document
        assert root.tag == "{http://www.w3.org/2000/svg}svg"
    as_png = halfcar.fit(loaded, base_dir=STUDIES, plot_dir=tmp_path / "png", plot_format="png")
    assert_same(as_png, plotted, skip=timing + plots + ("/warnings", "/correlation/matrix"))
    for i in range(3):
        png = tmp_path / "png" / f"fit_loop{i + 1}.png"
        assert as_png["loops"][i]["plot"] == str(png)
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ValueError, match=r"plot_format: 'gif' is not allowed"):
        halfcar.fit(loaded, base_dir=STUDIES, plot_dir=tmp_path, plot_format="gif")


def test_load_spec_merges_base_like_the_cli(cli, tmp_path):
    study = STUDIES / "comfort_vs_road_holding.json"
    loaded = halfcar.load_spec(study)
    assert "base" not in loaded
    seed = json.loads(SEED.read_text())
    assert loaded["vehicle"] == seed["vehicle"] and loaded["road"] == seed["road"]
    assert loaded["study"] == json.loads(study.read_text())["study"]
    # The merged document is a study the CLI runs to the same summary from anywhere.
    other = tmp_path / "elsewhere"
    other.mkdir()
    file = write_json(other / "study.json", loaded)
    code, _, err = cli.run("run", file, "--out", tmp_path / "out", "--no-plots", "-q")
    assert code == 0, err


def test_load_spec_makes_from_fit_and_loop_files_absolute(cli, tmp_path):
    # A design whose front spring comes from the shipped fit result, relative to the spec.
    spec = json.loads(SEED.read_text())
    for key in ("stiffness", "alpha", "damping", "bouc_wen"):
        del spec["vehicle"]["front"][key]
    spec["vehicle"]["front"]["from_fit"] = "fit.json"
    (tmp_path / "fit.json").write_text((RESULTS / "fit_example" / "fit.json").read_text())
    file = write_json(tmp_path / "from_fit.json", spec)
    expected = cli.json("evaluate", file)
    loaded = halfcar.load_spec(file)
    assert loaded["vehicle"]["front"]["from_fit"] == str(tmp_path / "fit.json")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    cwd = os.getcwd()
    try:
        os.chdir(elsewhere)
        result = halfcar.evaluate(loaded)
        assert_same(halfcar.evaluate(file), expected)
        with pytest.raises(halfcar.SpecError) as relative:
            halfcar.evaluate(spec)  # "fit.json" is not in the current directory
    finally:
        os.chdir(cwd)
    assert relative.value.path == "/vehicle/front/from_fit"
    assert_same(result, expected, skip=("/spec",))
    fit_spec = halfcar.load_spec(STUDIES / "fit_example.json")
    assert all(os.path.isabs(loop["file"]) and os.path.exists(loop["file"])
               for loop in fit_spec["loops"])


# ---- errors ---------------------------------------------------------------------------------

def _bad(edit):
    spec = json.loads(SEED.read_text())
    edit(spec)
    return spec


BAD_SPECS = {
    "negative damping": (_bad(lambda s: s["vehicle"]["front"].update(damping=-5)),
                         "/vehicle/front/damping"),
    "unknown key": (_bad(lambda s: s["road"].update(sped=3)), "/road/sped"),
    "missing block": (_bad(lambda s: s.pop("road")), "/road"),
    "wrong type": (_bad(lambda s: s["control"].update(law=3)), "/control/law"),
    "bad bouc_wen": (_bad(lambda s: s["vehicle"]["rear"]["bouc_wen"].update(beta=-1, gamma=0)),
                     "/vehicle/rear/bouc_wen"),
    "bad option": (_bad(lambda s: s.update(linearization={"anderson_mixing": 1.5})),
                   "/linearization/anderson_mixing"),
    "not an object": ([1, 2], ""),
}


@pytest.mark.parametrize("case", sorted(BAD_SPECS))
def test_spec_error_is_the_cli_line_with_its_pointer(cli, tmp_path, case):
    spec, pointer = BAD_SPECS[case]
    code, message = cli.error("evaluate", write_json(tmp_path / "bad.json", spec))
    assert code == 2
    with pytest.raises(halfcar.SpecError) as error:
        halfcar.evaluate(spec)
    assert str(error.value) == message
    assert error.value.path == pointer
    assert isinstance(error.value, ValueError)


def test_file_errors_name_the_file(cli, tmp_path):
    missing = tmp_path / "missing.json"
    code, message = cli.error("evaluate", missing)
    with pytest.raises(halfcar.SpecError) as error:
        halfcar.evaluate(missing)
    assert (code, str(error.value), error.value.path) == (2, message, None)
    malformed = tmp_path / "malformed.json"
    malformed.write_text('{"vehicle": ')
    code, message = cli.error("evaluate", malformed)
    with pytest.raises(halfcar.SpecError) as error:
        halfcar.evaluate(malformed)
    assert (code, str(error.value), error.value.path) == (2, message, None)
    for call in (halfcar.load_spec, halfcar.simulate, halfcar.fit, halfcar.run_study):
        with pytest.raises(halfcar.SpecError, match="missing.json: cannot open file"):
            call(missing)


def test_study_and_fit_errors_carry_their_pointer(cli, tmp_path):
    study = halfcar.load_spec(STUDIES / "preview_per_speed.json")
    study["study"]["objectives"][0]["metric"] = "/rms/body/heave"
    code, message = cli.error("run", write_json(tmp_path / "s.json", study), "--out",
                              tmp_path / "cli", "-q", "--no-plots")
    with pytest.raises(halfcar.SpecError) as error:
        halfcar.run_study(study, progress=False)
    assert (code, str(error.value), error.value.path) == (2, message, "/study/objectives/0/metric")

    fit = halfcar.load_spec(STUDIES / "fit_example.json")
    fit["starts"] = 0
    code, message = cli.error("fit", write_json(tmp_path / "f.json", fit))
    with pytest.raises(halfcar.SpecError) as error:
        halfcar.fit(fit)
    assert (code, str(error.value), error.value.path) == (2, message, "/starts")

    base = json.loads((STUDIES / "preview_per_speed.json").read_text())
    base["base"] = "nowhere.json"
    with pytest.raises(halfcar.SpecError) as error:
        halfcar.run_study(base, base_dir=STUDIES)
    assert error.value.path == "/base"


def test_solver_error_is_the_cli_exit_3(cli, tmp_path):
    spec = _bad(lambda s: s.update(linearization={"max_iterations": 1}))
    code, message = cli.error("evaluate", write_json(tmp_path / "s.json", spec))
    assert code == 3
    with pytest.raises(halfcar.SolverError) as error:
        halfcar.evaluate(spec)
    assert str(error.value) == message
    assert isinstance(error.value, RuntimeError)


def test_bad_python_values_raise_and_do_not_crash():
    spec = json.loads(SEED.read_text())
    with pytest.raises(TypeError, match="/road/speed"):
        halfcar.evaluate(_bad(lambda s: s["road"].update(speed=object())))
    with pytest.raises(TypeError, match="not a string"):
        halfcar.evaluate(_bad(lambda s: s["road"].update({1: 2})))
    with pytest.raises(halfcar.SpecError) as error:
        halfcar.evaluate(_bad(lambda s: s["road"].update(speed=float("nan"))))
    assert error.value.path == "/road/speed"
    with pytest.raises(halfcar.SpecError) as error:  # read as the double JSON would give
        halfcar.evaluate(_bad(lambda s: s.update(linearization={"max_iterations": 10**30})))
    assert error.value.path == "/linearization/max_iterations"
    with pytest.raises(halfcar.SpecError):
        halfcar.evaluate(42)
    deep = []
    for _ in range(100000):
        deep = [deep]
    with pytest.raises(ValueError, match="deeper"):
        halfcar.evaluate(dict(spec, name=deep))
    with pytest.raises(ValueError, match="threads"):
        halfcar.run_study(STUDIES / "preview_per_speed.json", threads=-1)
    with pytest.raises(ValueError, match="plot_format: 'gif' is not allowed"):
        halfcar.run_study(STUDIES / "preview_per_speed.json", plot_format="gif")
    assert halfcar.evaluate(spec)["linearization"]["iterations"] > 0


def test_every_function_has_a_docstring_that_points_to_the_format():
    for name in ("evaluate", "simulate", "run_study", "fit", "read_results", "load_spec"):
        doc = getattr(halfcar, name).__doc__
        assert doc and len(doc) > 200, name
    assert "docs/spec.md" in halfcar.evaluate.__doc__
    assert "docs/studies.md" in halfcar.run_study.__doc__
    assert "docs/fitting.md" in halfcar.fit.__doc__
    assert halfcar.SpecError.__doc__ and halfcar.SolverError.__doc__
    assert halfcar.__version__ == json.loads((RESULTS / "seed_paper" / "summary.json")
                                             .read_text())["version"]


def test_compare_is_the_cli_table(cli, tmp_path):
    seed = STUDIES / "seed_vehicle.json"
    passive = halfcar.load_spec(seed)
    passive["control"]["law"] = "passive"
    file = tmp_path / "passive.json"
    file.write_text(json.dumps(passive))
    code, out, err = cli.run("compare", seed, file, "--csv", tmp_path / "t.csv")
    assert code == 0, err
    table = halfcar.compare(seed, passive)
    import csv
    with open(tmp_path / "t.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert list(table.index) == [r[0] for r in rows[1:]]
    assert list(table.columns) == ["label", "unit", str(seed), "design 2", "design 2 change [%]"]
    for r in rows[1:]:
        assert table.loc[r[0], str(seed)] == float(r[3])
        assert table.loc[r[0], "design 2"] == float(r[4])
        assert table.loc[r[0], "unit"] == r[2]
    with pytest.raises(ValueError):
        halfcar.compare(seed)
