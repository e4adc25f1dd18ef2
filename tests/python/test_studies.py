"""run_study and read_results against the CLI's files: the same numbers, bit for bit."""
import csv
import json
import math
import pickle
import xml.etree.ElementTree

import numpy as np
import pandas as pd
import pytest

import halfcar
from conftest import RESULTS, STUDIES, assert_same

# Run times differ from run to run; everything else is deterministic.
TIMING = {"/wall_time", "/result/wall_time", "/pareto/wall_time"} | {f"/runs/{i}/wall_time" for i in range(10)} | {
    f"/pareto/runs/{i}/wall_time" for i in range(100)}


def _numbers(text):
    """A CSV field as the library wrote it: a number (int or float) or text."""
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def read_csv_exactly(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], [[_numbers(x) for x in row] for row in rows[1:]]


def assert_frame_is_csv(frame, path, index=None, skip_columns=()):
    header, rows = read_csv_exactly(path)
    frame = frame.reset_index() if index else frame
    assert list(frame.columns) == header
    assert len(frame) == len(rows)
    for j, name in enumerate(header):
        if name in skip_columns:
            continue
        column = frame[name].tolist()
        expected = [row[j] for row in rows]
        if all(isinstance(x, int) for x in expected):
            assert frame[name].dtype == np.int64, name
        for got, want in zip(column, expected):
            if isinstance(want, str) and want == "":
                assert got == "" or got is None, name  # None: an unjudged verification flag
            elif want in ("true", "false") and isinstance(got, (bool, np.bool_)):
                assert got == (want == "true"), (name, got, want)  # `feasible`, read as bool
            elif isinstance(want, (int, float)):
                assert got == want or (math.isnan(got) and math.isnan(want)), (name, got, want)
            else:
                assert got == want, (name, got, want)


def assert_result_is_folder(result, folder):
    assert_frame_is_csv(result.evaluations, folder / "evaluations.csv", index=True)
    assert result.evaluations.index.name == "evaluation"
    if (folder / "pareto.csv").exists():
        assert_frame_is_csv(result.pareto, folder / "pareto.csv")
    else:
        assert result.pareto is None
    for name, table in result.tables.items():
        assert_frame_is_csv(table, folder / (name + ".csv"))
    assert_same(result.summary, json.loads((folder / "summary.json").read_text()))
    best = folder / "best_design.json"
    if best.exists():
        assert_same(result.best_design, json.loads(best.read_text()))
    else:
        assert result.best_design is None


@pytest.mark.parametrize("name", ["seed_paper", "comfort_vs_road_holding", "preview_per_speed",
                                  "strong_hysteresis_verified"])
def test_read_results_of_the_shipped_results(name):
    result = halfcar.read_results(RESULTS / name)
    assert_result_is_folder(result, RESULTS / name)
    assert len(result.evaluations) == result.summary["evaluations"]["requested"]
    assert (result.evaluations["status"] == "ok").all()
    assert "/rms/body/heave_acceleration" in result.evaluations.columns


@pytest.mark.parametrize("name", ["comfort_vs_road_holding", "preview_per_speed"])
def test_run_study_is_the_cli_run(cli, tmp_path, name):
    study = STUDIES / (name + ".json")
    code, _, err = cli.run("run", study, "--out", tmp_path / "cli", "--no-plots", "-q")
    assert code == 0, err
    result = halfcar.run_study(study, out=tmp_path / "py", progress=False, plots=False)
    assert result.directory == str(tmp_path / "py")
    assert_result_is_folder(result, tmp_path / "py")
    cli_result = halfcar.read_results(tmp_path / "cli")
    assert_same(result.summary, cli_result.summary, skip=TIMING)
    pd.testing.assert_frame_equal(result.evaluations.drop(columns="wall_time"),
                                  cli_result.evaluations.drop(columns="wall_time"))
    assert_same(result.best_design, cli_result.best_design)
    if result.pareto is not None:
        pd.testing.assert_frame_equal(result.pareto, cli_result.pareto)


@pytest.mark.parametrize("name", ["comfort_vs_road_holding", "preview_per_speed"])
def test_run_study_reproduces_the_shipped_results(tmp_path, name):
    # The shipped results came from the same program: the same designs and numbers.
    result = halfcar.run_study(STUDIES / (name + ".json"), out=tmp_path, progress=False,
                               plots=False)
    shipped = halfcar.read_results(RESULTS / name)
    pd.testing.assert_frame_equal(result.evaluations.drop(columns="wall_time"),
                                  shipped.evaluations.drop(columns="wall_time"))
    if shipped.pareto is not None:
        pd.testing.assert_frame_equal(result.pareto, shipped.pareto)


def test_a_verified_and_corrected_study_gives_its_tables(tmp_path):
    # study.verify with correct: verification.csv and correction.csv as DataFrames, the same
    # numbers as the shipped folder (simulations are deterministic: the seeds are the spec's).
    name = "strong_hysteresis_verified"
    result = halfcar.run_study(STUDIES / (name + ".json"), out=tmp_path, progress=False, plots=False)
    shipped = halfcar.read_results(RESULTS / name)
    for table in ("verification", "correction"):
        assert table in result.tables
        drop = [c for c in ("wall_time", "source") if c in result.tables[table].columns]
        pd.testing.assert_frame_equal(result.tables[table].drop(columns=drop),
                                      shipped.tables[table].drop(columns=drop))
    verification = result.tables["verification"]
    assert list(verification["design"]) == ["optimum", "linear optimum"]
    assert list(verification["agrees"]) == [True, False]
    stroke = "/rms/front/suspension_stroke"
    # The linear optimum sits on the 11 mm limit in the linearization and beyond it on the car.
    linear = verification.set_index("design").loc["linear optimum"]
    assert linear[stroke + " equivalent_linear"] == pytest.approx(0.011, rel=1e-8)
    assert linear[stroke + " nonlinear_estimate"] > 0.011 + 3 * linear[stroke + " monte_carlo_stderr"]
    assert result.best_design["corrected"]["settled"] is True
    assert result.summary["correction"]["runs"][0]["settled"] is True
    assert any(w.startswith("verification: linear optimum: ") for w in result.summary["warnings"])


def test_sweep_of_the_paper_study_is_the_cli_run(cli, tmp_path):
    # The paper's sweep without its Monte Carlo figures (the long part; tested in C++).
    study = halfcar.load_spec(STUDIES / "seed_paper.json")
    del study["study"]["monte_carlo"]
    file = tmp_path / "seed_paper.json"
    file.write_text(json.dumps(study))
    code, _, err = cli.run("run", file, "--out", tmp_path / "cli", "--no-plots", "-q")
    assert code == 0, err
    result = halfcar.run_study(study, out=tmp_path / "py", threads=2, progress=False, plots=False)
    cli_result = halfcar.read_results(tmp_path / "cli")
    assert_same(result.summary, cli_result.summary, skip=TIMING)
    pd.testing.assert_frame_equal(result.evaluations.drop(columns="wall_time"),
                                  cli_result.evaluations.drop(columns="wall_time"))
    for name, table in cli_result.tables.items():
        pd.testing.assert_frame_equal(result.tables[name], table)
    shipped = halfcar.read_results(RESULTS / "seed_paper")
    pd.testing.assert_frame_equal(result.evaluations.drop(columns="wall_time"),
                                  shipped.evaluations.drop(columns="wall_time"))
    assert_same(result.best_design, shipped.best_design)


def test_run_study_resumes_and_keeps_nothing_without_out(tmp_path):
    study = STUDIES / "preview_per_speed.json"
    first = halfcar.run_study(study, out=tmp_path, progress=False, plots=False)
    again = halfcar.run_study(study, out=tmp_path, progress=False, plots=False)
    assert again.summary["evaluations"]["computed"] == 0
    assert again.summary["evaluations"]["from_store"] > 0
    assert (again.evaluations["source"] != "computed").all()
    pd.testing.assert_frame_equal(first.evaluations.drop(columns=["wall_time", "source"]),
                                  again.evaluations.drop(columns=["wall_time", "source"]))
    temporary = halfcar.run_study(halfcar.load_spec(study), progress=False)
    assert temporary.directory is None
    assert temporary.summary["evaluations"]["computed"] > 0
    pd.testing.assert_frame_equal(first.evaluations.drop(columns=["wall_time", "source"]),
                                  temporary.evaluations.drop(columns=["wall_time", "source"]))
    # Plain data: the whole result pickles.
    back = pickle.loads(pickle.dumps(temporary))
    pd.testing.assert_frame_equal(back.evaluations, temporary.evaluations)
    assert back.summary == temporary.summary
    assert "preview_per_speed" in repr(back)


def test_failed_evaluations_are_rows_with_their_reason(tmp_path):
    study = halfcar.load_spec(STUDIES / "preview_per_speed.json")
    study["linearization"] = {"max_iterations": 50}
    study["study"] = {
        "kind": "sweep",
        "variables": [{"path": "/linearization/max_iterations", "values": [50, 1]}],
    }
    result = halfcar.run_study(study, progress=False)
    ev = result.evaluations
    assert list(ev["status"]) == ["ok", "failed"]
    assert ev["reason"].iloc[0] == "" and "converge" in ev["reason"].iloc[1]
    assert math.isnan(ev["/rms/body/heave_acceleration"].iloc[1])
    assert ev["/rms/body/heave_acceleration"].dtype == np.float64


def test_a_10000_row_study_reads_into_a_dataframe_row_for_row(tmp_path):
    # The shipped Pareto study's folder with its evaluations repeated to 10,000 rows (about
    # 35 columns). How long it takes is bench/python_dataframe_bench.py's to measure: a timed
    # assertion here failed whenever another test loaded this 2-core machine.
    import shutil
    folder = tmp_path / "big"
    shutil.copytree(RESULTS / "comfort_vs_road_holding", folder)
    header, *rows = (folder / "evaluations.csv").read_text().splitlines()
    lines = [header]
    for i in range(10_000):
        lines.append(str(i) + rows[i % len(rows)][rows[i % len(rows)].index(","):])
    (folder / "evaluations.csv").write_text("\n".join(lines) + "\n")
    result = halfcar.read_results(folder)
    assert result.evaluations.shape[0] == 10_000
    assert list(result.evaluations.index[:3]) == [0, 1, 2]
    original = halfcar.read_results(RESULTS / "comfort_vs_road_holding").evaluations
    repeated = result.evaluations.iloc[len(rows) + 5]
    assert repeated.equals(original.iloc[5])


def test_run_study_draws_svg_figures_like_the_cli(cli, tmp_path):
    # plot_format="svg" is `halfcar run --plot-format svg`: the same whole SVG documents,
    # named in the summary, and no PNG.
    study = STUDIES / "comfort_vs_road_holding.json"
    code, _, err = cli.run("run", study, "--out", tmp_path / "cli", "--plot-format", "svg", "-q")
    assert code == 0, err
    result = halfcar.run_study(study, out=tmp_path / "py", progress=False, plot_format="svg")
    for directory in (tmp_path / "cli", tmp_path / "py"):
        assert not list(directory.glob("*.png")), directory
        assert not list(directory.glob("*.partial*")), directory
    figures = sorted(p.name for p in (tmp_path / "py").glob("*.svg"))
    assert "pareto.svg" in figures
    assert figures == sorted(p.name for p in (tmp_path / "cli").glob("*.svg"))
    for name in figures:
        root = xml.etree.ElementTree.parse(tmp_path / "py" / name).getroot()
        assert root.tag == "{http://www.w3.org/2000/svg}svg", name
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert result.directory == str(tmp_path / "py")
    # The front is drawn over the evaluations of evaluations.csv, which is whole before the
    # figures are drawn: a point at least per feasible row (the axes span those), the
    # infeasible ones apart.
    pareto = (tmp_path / "py" / "pareto.svg").read_text()
    assert "feasible evaluations" in pareto and "infeasible evaluations" in pareto
    assert pareto.count("<use xlink:href='#gpPt") >= int(result.evaluations["feasible"].sum())


def _infeasible_study():
    study = halfcar.load_spec(STUDIES / "seed_vehicle.json")
    study["name"] = "damper"
    study["study"] = {
        "kind": "optimize",
        "variables": [{"path": "/vehicle/front/damping", "lower": 500, "upper": 3000}],
        "objectives": [{"metric": "/rms/body/heave_acceleration"}],
        "constraints": [{"metric": "/rms/front/suspension_stroke", "max": 0.001}],
        "optimizer": {"library": "nlopt", "algorithm": "LN_COBYLA", "max_evaluations": 10}}
    return study


def test_an_infeasible_study_warns_with_the_cli_line(cli, tmp_path):
    study = _infeasible_study()
    file = tmp_path / "damper.json"
    file.write_text(json.dumps(study))
    code, _, err = cli.run("run", file, "--out", tmp_path / "cli", "--no-plots", "-q")
    assert code == 5, err
    with pytest.warns(halfcar.InfeasibleStudyWarning) as caught:
        result = halfcar.run_study(study, out=tmp_path / "py", progress=False, plots=False)
    assert not result.feasible
    assert "no feasible design" in repr(result)
    line = [x for x in err.splitlines() if ": infeasible: " in x][0]
    assert str(caught[0].message) == line
    assert result.best_design["feasible"] is False
    assert result.best_design["constraint_violation"] > 0
    assert (~result.evaluations["feasible"]).all()
    feasible = dict(study, name="fine")
    feasible["study"] = dict(study["study"], constraints=[
        {"metric": "/rms/front/suspension_stroke", "max": 0.02}])
    assert halfcar.run_study(feasible, progress=False).feasible


def test_units_name_every_column_as_the_cli_file(tmp_path):
    result = halfcar.run_study(STUDIES / "preview_per_speed.json", out=tmp_path, progress=False,
                               plots=False)
    assert list(result.units) == ["evaluation"] + list(result.evaluations.columns)
    header, rows = read_csv_exactly(tmp_path / "evaluations_units.csv")
    assert header == ["column", "unit"]
    assert result.units == {r[0]: ("" if r[1] == "" else str(r[1])) for r in rows}
    assert result.units["/rms/front/tyre_deflection"] == "m"
    assert result.units["/control/preview_distance"] == "m"
    assert result.units["wall_time"] == "s"
    assert halfcar.outputs().set_index("name").loc["/rms/<axle>/stroke_velocity", "unit"] == \
        result.units["/rms/front/stroke_velocity"]


def _report_charts(folder):
    # The chart specs report.html draws, read from the page itself.
    import json
    import re
    html = (folder / "report.html").read_text(encoding="utf-8")
    data = re.search(r'<script type="application/json" id="halfcar-data">(.*?)</script>', html, re.S).group(1)
    return [chart["spec"] for chart in json.loads(data)["charts"]]


@pytest.mark.parametrize("study", ["comfort_vs_road_holding", "seed_paper", "preview_per_speed"])
def test_charts_are_the_specs_the_report_draws(study):
    result = halfcar.read_results(RESULTS / study)
    charts = result.charts()
    assert charts == _report_charts(RESULTS / study)
    for spec in charts:
        assert spec["$schema"] == "https://vega.github.io/schema/vega-lite/v5.json"
        assert (RESULTS / study / (spec["usermeta"]["halfcar"]["source"] + ".csv")).is_file()
        for layer in spec["layer"]:
            for channel in ("x", "y"):
                title = layer["encoding"][channel]["title"]  # the quantity and its unit
                assert "[" in title or title == "evaluation", title


def test_charts_of_a_run_into_a_temporary_folder_are_kept(tmp_path):
    result = halfcar.run_study(STUDIES / "comfort_vs_road_holding.json", progress=False)
    assert result.directory is None
    charts = result.charts()
    assert [c["name"] for c in charts] == ["pareto"]
    front = [layer for layer in charts[0]["layer"] if layer["name"] == "front"][0]
    assert len(front["data"]["values"]) == len(result.pareto)
    out = halfcar.run_study(STUDIES / "comfort_vs_road_holding.json", out=tmp_path, progress=False, plots=False)
    assert (tmp_path / "report.html").is_file()
    assert out.charts() == _report_charts(tmp_path)
