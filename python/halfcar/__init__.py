"""halfcar: random-road response, preview LQR control and design studies of a half car with
hysteretic (Bouc-Wen) suspension springs, from Python.

The functions run the same C++ library as the ``halfcar`` command line program and return its
JSON documents as plain Python objects (dicts, lists, floats), so a result compares equal to
``json.loads`` of the CLI's output:

    evaluate(spec)            halfcar evaluate SPEC       one design's equivalent-linear rms
    simulate(spec)            halfcar simulate SPEC       Monte Carlo check of one design
    run_study(study, out)     halfcar run STUDY --out     sweeps, optimization, Pareto fronts
    fit(fit_spec)             halfcar fit FIT             Bouc-Wen parameters from loops
    read_results(directory)   the files a study run left
    load_spec(path)           a spec file, independent of its directory
    outputs()                 halfcar outputs             every output: name, unit, meaning
    compare(a, b, ...)        halfcar compare A B ...     designs side by side

A spec is a dict (the JSON document), or the path of a JSON file (str or os.PathLike). The
formats are those of the CLI: docs/spec.md (design specs), docs/simulation.md (the
``monte_carlo`` block), docs/studies.md (studies), docs/fitting.md (fit specs); the JSON Schema
of all three documents is docs/spec.schema.json. SI units everywhere.

Bad input raises SpecError (``.path`` is the JSON Pointer of the offending value), a numerical
failure raises SolverError; their messages are the CLI's error lines. The C++ work runs without
the GIL, so a concurrent.futures.ThreadPoolExecutor evaluates designs in parallel; results are
plain picklable objects, so dask.distributed and multiprocessing can ship them.
"""

import os
import tempfile
import warnings as _warnings

from ._errors import InfeasibleStudyWarning, SolverError, SpecError
from . import _core

__version__ = _core.__version__

__all__ = ["evaluate", "simulate", "run_study", "fit", "read_results", "load_spec", "outputs",
           "compare", "StudyResult", "SpecError", "SolverError", "InfeasibleStudyWarning",
           "__version__"]


def _route(spec, base_dir):
    """(document, file, base_dir) for the C++ routes: a dict goes as it is, a path is read
    there (so that file errors are the CLI's)."""
    if base_dir is not None:
        base_dir = os.fsdecode(os.fspath(base_dir))
    if isinstance(spec, dict):
        return spec, None, base_dir
    if isinstance(spec, (str, bytes, os.PathLike)):
        return None, os.fsdecode(os.fspath(spec)), base_dir
    return spec, None, base_dir


def evaluate(spec, gradient=None, *, gradient_of=None, base_dir=None):
    """Equivalent-linear rms response of one design: ``halfcar evaluate SPEC``.

    The Bouc-Wen springs are statistically linearized, the optimal preview LQR is designed on
    the linear model, and the rms responses come from the spectral decomposition of the
    road-step response, iterated to a fixed point.

    spec: a design spec as a dict or the path of its JSON file. It holds the blocks
        ``vehicle`` (masses, axles with damping, stiffness, alpha, ``bouc_wen`` or
        ``from_fit``, optional ``rattle_space``; optional ``points``), ``road`` (roughness or
        ``iso8608_class``, speed), ``control`` (``law`` "passive" or
        "preview_lqr", preview_distance, weights) and optionally ``linearization``; a
        ``monte_carlo`` block and a ``name`` may be present and are ignored. Every field, its
        unit and range: docs/spec.md. Example: studies/seed_vehicle.json.
    gradient: None, or the design fields to differentiate along: a JSON Pointer such as
        ``"/vehicle/front/damping"``, ``"all"`` (every continuous field; no LQR weights for a
        passive design) or a list of them, as ``halfcar evaluate SPEC --gradient PTR``. The
        result then gains the CLI's ``gradient`` block, ``{output: {field: derivative}}``:
        the exact derivatives, through the fixed point, of every differentiable output (the
        rms values, the ride, road-holding, working-space and health measures,
        ``/performance_index`` and ``/linearization/<axle>/C_eq``, ``K_eq``), e.g.
        ``result["gradient"]["/comfort/driver/total_value"]["/vehicle/front/damping"]`` in
        (m/s^2)/(N s/m). A pointer that names no such field raises SpecError whose ``.path``
        is that pointer. Fields: docs/spec.md.
    gradient_of: None, or the outputs whose derivatives the block gives (a JSON Pointer or a
        list), as ``--gradient-of``: a few outputs come by the cheaper reduced route. One that
        is no differentiable output of the design raises SpecError.
    base_dir: the directory relative ``from_fit`` files resolve against; default: the spec
        file's directory, or the current directory for a dict.

    Returns the CLI's JSON document as a dict: ``rms`` (front/rear tyre_deflection,
    suspension_stroke, control_force, hysteretic_displacement, stroke_velocity; body
    heave_acceleration, pitch_acceleration and their ISO 2631-1 ``*_weighted`` values;
    ``points.<name>`` for the spec's ``vehicle.points``), ``comfort`` (ISO 2631-1 total value
    and reaction at ``cg`` and every point), ``road_holding`` (static and dynamic tyre load,
    their ratio, lift-off probability per axle), ``working_space`` (bump-stop exceedance
    probability and hits per km, axles with ``rattle_space``), ``road`` (roughness,
    iso8608_class, speed as resolved), ``performance_index`` (controlled designs),
    ``linearization`` (converged, iterations, residual, C_eq/K_eq per axle), ``controller``,
    ``spec`` (the spec as given) and ``version``. Any number in it is a study metric by its
    JSON Pointer, e.g. ``/rms/body/heave_acceleration``.

    Raises SpecError for bad input (``.path`` names the field), SolverError when the fixed
    point or the Riccati solution fails. Releases the GIL while it computes.
    """
    pointers = _gradient_pointers(gradient)
    outputs = _gradient_pointers(gradient_of, "gradient_of", "a JSON Pointer string")
    document, file, base = _route(spec, base_dir)
    return _core.evaluate(document, file, base, pointers, outputs)


def _gradient_pointers(gradient, name="gradient", expected="a JSON Pointer string or \"all\""):
    if gradient is None:
        return []
    if isinstance(gradient, str):
        return [gradient]
    pointers = list(gradient)
    for pointer in pointers:
        if not isinstance(pointer, str):
            raise TypeError(f"{name}: expected {expected}, got "
                            f"{type(pointer).__name__} {pointer!r}")
    return pointers


def simulate(spec, histories=False, *, base_dir=None):
    """Monte Carlo check of one design: ``halfcar simulate SPEC``.

    Random roads by the spectral representation, the nonlinear Bouc-Wen half car integrated
    (RK4) under the preview LQR of the converged equivalent-linear model, pooled rms with
    standard errors and 95 % intervals next to the equivalent-linear and band-limited linear
    values.

    spec: a design spec (see evaluate; docs/spec.md) with an optional ``monte_carlo`` block
        (realizations, duration, transient, time_step, seed, frequencies, cutoff_frequency,
        jitter, actuator, threads: docs/simulation.md). A dict or the path of a JSON file.
    histories: also return realization 0's time histories and the Welch PSD of its road,
        the numbers of the CLI's ``--histories`` files, as NumPy arrays.
    base_dir: as in evaluate.

    Returns the CLI's document as a dict: ``rms``, ``rms_stderr``, ``rms_ci95``,
    ``equivalent_linear`` (the evaluate document), ``band_limited_linear``, ``monte_carlo``
    (settings and run facts), ``realizations``, ``seed``, ``spec``, ``version``. With
    histories=True it also has ``histories``: ``first_realization`` (first_realization.csv's
    columns, e.g. ``time_s``, ``road_front_m``, ``front_suspension_stroke_m``, one float64
    array each), ``road_psd`` (road_psd.csv's columns, e.g. ``frequency_hz``,
    ``displacement_psd_m2_per_rad_per_s``) and ``welch_segment`` (samples per segment).

    Raises SpecError or SolverError (a realization diverged). Releases the GIL; the
    realizations run on ``monte_carlo.threads`` threads (default all cores).
    """
    document, file, base = _route(spec, base_dir)
    return _core.simulate(document, file, base, bool(histories))


class StudyResult:
    """What a study run leaves, read back: run_study and read_results return it.

    evaluations: pandas DataFrame of evaluations.csv, one row per evaluation in the run's
        order, indexed by ``evaluation``: the variables' values (columns named by their JSON
        Pointers into the design, e.g. ``/control/preview_distance``), every number of the
        evaluate output (columns named by their JSON Pointers, e.g.
        ``/rms/body/heave_acceleration``; NaN where the evaluation failed), then ``status``
        ("ok" or "failed"), ``reason``, ``wall_time`` [s] and ``source`` ("computed",
        "store" or "repeat"). The labels of the output (``/road/iso8608_class``,
        ``/comfort/cg/reaction``, ...) and a variable of strings (``/control/law``) are columns
        of str; a study with constraints has ``feasible`` (bool).
    units: dict of evaluations_units.csv, ``{column: SI unit}`` for every column of
        ``evaluations`` ("" for text; None for a folder written before it existed).
    feasible: whether a design met the study's constraints (an optimize study: in every run);
        False is the CLI's exit code 5, and run_study then warns (InfeasibleStudyWarning).
    pareto: DataFrame of pareto.csv (the non-dominated designs: variables, objectives,
        constraint metrics) for a Pareto study, else None.
    summary: dict of summary.json: counts, wall time, the best design or the optimizer's
        result, the study as given, the program version (docs/studies.md).
    best_design: dict of best_design.json, a design spec evaluate accepts (the sweep's best
        feasible design, the optimum, or the Pareto knee), None when the study has none (a
        ``for_each`` optimization has one per run: ``summary["runs"][i]["best"]["design"]``).
    tables: the other CSV files (figures, convergence, optimum, pareto_knee, Monte Carlo
        figures; with ``study.verify`` verification and verification_units, with its
        ``correct`` correction) as DataFrames, by file stem; the verification's ``agrees``
        columns and the correction's ``feasible_simulated`` and ``chosen`` are bool (None
        where a metric was not judged).
    directory: the results folder, or None when run_study wrote into a temporary one.

    charts() returns the report's charts (report.html) as Vega-Lite specs.
    """

    def __init__(self, summary, evaluations, pareto, best_design, tables, directory,
                 units=None, charts=None):
        self.summary = summary
        self.evaluations = evaluations
        self.pareto = pareto
        self.best_design = best_design
        self.tables = tables
        self.directory = directory
        self.units = units
        self.feasible = bool(summary.get("feasible", True))
        self._charts = charts

    def charts(self):
        """The charts of the study's report as Vega-Lite (v5) specs, each a dict with its data
        inline, exactly as report.html draws them: the Pareto front (with the cloud of all
        evaluations, the knee and any Monte Carlo verification), each sweep and Monte Carlo
        figure, the convergence and the for_each optima. Every axis names its quantity and unit.
        Each spec has ``name`` and ``title``; ``usermeta["halfcar"]["source"]`` names the CSV
        file it draws.

        In JupyterLab, ``IPython.display.display({"application/vnd.vegalite.v5+json": spec},
        raw=True)`` draws one; Altair reads one with ``altair.Chart.from_dict(spec)``.
        """
        if self._charts is None:
            self._charts = _core.study_charts(self.directory)
        return [dict(spec) for spec in self._charts]

    def __repr__(self):
        counts = self.summary.get("evaluations", {})
        return (f"<StudyResult {self.summary.get('name')!r} ({self.summary.get('kind')}): "
                f"{len(self.evaluations)} evaluations, {counts.get('failed', 0)} failed"
                + ("" if self.feasible else ", no feasible design")
                + (f", in {self.directory}>" if self.directory else ">"))


def _frame(columns):
    import pandas as pd
    return pd.DataFrame(columns)


def _read_results(directory, shown_directory):
    summary = _core.read_json(os.path.join(directory, "summary.json"))
    tables = {}
    for name in sorted(os.listdir(directory)):
        if name.endswith(".csv"):
            tables[name[:-4]] = _frame(_core.read_table(os.path.join(directory, name)))
    if "evaluations" not in tables:
        raise SpecError(os.path.join(directory, "evaluations.csv") +
                        ": cannot open file (missing or unreadable)")
    evaluations = tables.pop("evaluations")
    if "evaluation" in evaluations.columns:
        evaluations = evaluations.set_index("evaluation")
    if "feasible" in evaluations.columns:
        evaluations["feasible"] = (evaluations["feasible"]
                                   .map({"true": True, "false": False}).astype(bool))
    # The verification's and correction's true/false columns as bool (an unjudged metric's
    # empty "agrees" as None).
    for name, is_flag in (("verification", lambda c: c == "agrees" or c.endswith(" agrees")),
                          ("correction", lambda c: c in ("feasible_simulated", "chosen"))):
        if name in tables:
            frame = tables[name]
            for column in [c for c in frame.columns if is_flag(str(c))]:
                values = frame[column].map({"true": True, "false": False})
                frame[column] = values.astype(bool) if values.notna().all() else values.astype(object).where(values.notna(), None)
    units_table = tables.pop("evaluations_units", None)
    units = None
    if units_table is not None:
        units = {str(c): ("" if u is None else str(u))
                 for c, u in zip(units_table["column"], units_table["unit"])}
    pareto = tables.pop("pareto", None)
    best_file = os.path.join(directory, "best_design.json")
    best_design = _core.read_json(best_file) if os.path.isfile(best_file) else None
    # A temporary folder is gone once this returns: its charts are made now.
    charts = _core.study_charts(directory) if shown_directory is None else None
    return StudyResult(summary, evaluations, pareto, best_design, tables, shown_directory, units,
                       charts)


def _warn_if_infeasible(result):
    if not result.feasible:
        _warnings.warn(f"halfcar run: {result.summary.get('name')}: infeasible: "
                       f"{result.summary.get('infeasible', 'no design met the constraints')}",
                       InfeasibleStudyWarning, stacklevel=3)
    return result


def read_results(directory):
    """The results of a study run from its folder (``halfcar run``'s output directory, e.g.
    results/seed_paper): summary.json, evaluations.csv and the other CSV files, best_design.json.

    Numbers are read back exactly (the files hold the shortest text that reads back to the
    same double). Returns a StudyResult (evaluations, pareto, summary, best_design, tables).
    Raises SpecError naming a missing or malformed file.
    """
    directory = os.fsdecode(os.fspath(directory))
    return _read_results(directory, directory)


def run_study(study, out=None, threads=0, progress=True, *, plots=None, plot_format="png",
              report=None, base_dir=None):
    """Run a design study: ``halfcar run STUDY --out OUT``.

    study: a study as a dict or the path of its JSON file: a ``name``, the design blocks
        (inline, or merged over a ``base`` design spec file) and a ``study`` block with
        ``kind`` ("sweep", "optimize" or "pareto"), ``variables`` (JSON Pointers into the
        design with values or bounds), ``objectives`` and ``constraints`` (JSON Pointers into
        the evaluate output), the optimizer and figures. Format: docs/studies.md and
        docs/optimization.md; examples in studies/.
    out: the output directory, created if missing. It keeps the evaluation store, so running
        again into it resumes without recomputing any design. None: a temporary directory,
        read and deleted before returning (nothing is kept, nothing resumes).
    threads: parallel evaluations in sweeps and gradient batches; 0 takes the study's
        ``threads`` (default 0: all hardware threads). The results do not depend on it.
    progress: one-line progress reports on the process's standard error (the terminal that
        runs the interpreter or notebook server), as the CLI prints them.
    plots: draw the figures with gnuplot (default: True when ``out`` is given).
    plot_format: "png" (the default) or "svg" (vector), like ``halfcar run --plot-format``.
    report: write report.html, the study in one self-contained page (default: True when
        ``out`` is given, as ``halfcar run`` does; ``StudyResult.charts()`` has its charts).
    base_dir: the directory ``base`` and ``from_fit`` files resolve against; default: the
        study file's directory, or the current directory for a dict.

    Returns a StudyResult. Raises SpecError for a bad study (also for metric pointers the
    first design's output lacks), SolverError when the first design cannot be evaluated at
    all, ValueError for threads or plot_format out of range; later failures are rows with
    status "failed" and their reason. A study that ends without a design meeting its
    constraints (the CLI's exit code 5) returns its result with ``feasible`` False and warns
    (InfeasibleStudyWarning, the CLI's line). Releases the GIL
    while it runs (a KeyboardInterrupt takes effect when the run returns).
    """
    if not isinstance(threads, int) or isinstance(threads, bool) or not 0 <= threads <= 256:
        raise ValueError(f"threads: {threads!r} is not allowed (expected an integer in [0, 256]; "
                         "0 takes the study's threads)")
    if plot_format not in ("png", "svg"):
        raise ValueError(f"plot_format: {plot_format!r} is not allowed (expected \"png\" or "
                         "\"svg\")")
    document, file, base = _route(study, base_dir)
    if out is None:
        with tempfile.TemporaryDirectory(prefix="halfcar_study_") as tmp:
            _core.run_study(document, file, base, tmp, threads, bool(progress), bool(plots),
                            plot_format, bool(report))
            return _warn_if_infeasible(_read_results(tmp, None))
    out = os.fsdecode(os.fspath(out))
    _core.run_study(document, file, base, out, threads, bool(progress),
                    True if plots is None else bool(plots), plot_format,
                    True if report is None else bool(report))
    return _warn_if_infeasible(_read_results(out, out))


def fit(fit_spec, *, plot_dir=None, plot_format="svg", base_dir=None):
    """Fit Bouc-Wen spring parameters to measured force-displacement loops: ``halfcar fit``.

    fit_spec: a fit spec as a dict or the path of its JSON file: ``loops`` (CSV files with
        their time, displacement and force columns), optional ``fixed``, ``initial``,
        ``bounds``, ``loss``, ``starts``, ``max_iterations``. Format: docs/fitting.md; example:
        studies/fit_example.json.
    plot_dir: draw fit_loop<i>.svg (.png with plot_format="png"; measured against fitted
        loop) into this directory; the document names the files as written. None: no plots.
    plot_format: "svg" (vector, the default) or "png", like ``halfcar fit --plot-format``.
    base_dir: the directory relative loop files resolve against; default: the fit spec's
        directory, or the current directory for a dict.

    Returns the fit result document as a dict (parameters with standard errors and
    correlation, fit quality, solver summary, and ``suspension``/``bouc_wen`` blocks a design
    spec takes with ``"from_fit"``). The fit's warnings are also issued as UserWarning.
    Raises SpecError (bad spec, bad CSV: file:line:column), SolverError (no finite start) or
    ValueError (plot_format neither "svg" nor "png").
    """
    if plot_format not in ("svg", "png"):
        raise ValueError(f"plot_format: {plot_format!r} is not allowed (expected \"svg\" or "
                         "\"png\")")
    document, file, base = _route(fit_spec, base_dir)
    if plot_dir is not None:
        plot_dir = os.fsdecode(os.fspath(plot_dir))
    result, messages = _core.fit(document, file, base, plot_dir, plot_format)
    for message in messages:
        _warnings.warn("halfcar fit: " + message, UserWarning, stacklevel=2)
    return result


def compare(*designs, base_dir=None):
    """Designs side by side: ``halfcar compare SPEC_OR_RESULT... --csv FILE``.

    designs: two or more, each a design spec (a dict or the path of its JSON file; it is
        evaluated), an evaluate or simulate result (dict or file; simulate gives its Monte
        Carlo values) or a study's results folder (its best_design.json, evaluated).
    base_dir: the directory relative ``from_fit`` files of the dicts resolve against.

    Returns a pandas DataFrame indexed by ``output`` (the measure's JSON Pointer): ``label``,
    ``unit``, then each design's value (columns named by the file, or "design <i>" for a
    dict) and, after the first, ``<name> change [%]`` against the first; NaN where a design
    lacks the measure. The measures: ISO 2631-1 total value at every place, rms body heave
    acceleration, dynamic load coefficients, working space (axles with a rattle space), rms
    suspension strokes, tyre deflections and control forces.
    Raises SpecError or SolverError as evaluate does, ValueError for fewer than two designs.
    """
    import pandas as pd

    if len(designs) < 2:
        raise ValueError(f"designs: {len(designs)} is not allowed (expected two or more designs "
                         "to compare)")
    specs, files = [], []
    for d in designs:
        document, file, _ = _route(d, None)
        specs.append(document)
        files.append(file)
    if base_dir is not None:
        base_dir = os.fsdecode(os.fspath(base_dir))
    columns, order = _core.compare(specs, files, base_dir)
    frame = pd.DataFrame({name: columns[name] for name in order})
    for name in order[3:]:
        frame[name] = pd.to_numeric(frame[name].replace("", float("nan")))
    return frame.set_index("output")


def load_spec(path):
    """A spec file (design, study or fit spec) as a dict that no longer depends on its
    directory: the file references resolve as the CLI resolves them. A study's ``base`` design
    spec is merged into the design blocks (its blocks overridden key by key by the study's own)
    and dropped; ``from_fit`` of either axle and the ``file`` of each fit loop become absolute
    paths. Nothing else changes and nothing is validated yet, so the dict can be edited and
    then passed to evaluate, simulate, run_study or fit from any directory.

    Raises SpecError for a missing or malformed file or ``base`` (path "/base").
    """
    return _core.load_spec(os.fsdecode(os.fspath(path)))


def outputs():
    """Every output of ``evaluate`` and ``simulate``: ``halfcar outputs --format json``.

    Returns a pandas DataFrame, one row per output of the library's output table, with the
    columns ``name`` (its JSON Pointer in the result documents; ``<axle>`` stands for
    ``front`` or ``rear``, ``<place>`` for ``cg`` or a body point, ``<point>`` for a body
    point), ``unit`` (SI), ``label`` (as plots name it), ``description``, ``commands`` (the
    commands that give it), ``differentiable`` (it has an exact derivative,
    ``evaluate(spec, gradient=...)``), ``kind`` (number, count, label or matrix),
    ``controlled_only`` (only for ``preview_lqr`` designs) and, for labels, ``labels``.
    Any number among them names a study metric by its pointer.
    """
    import pandas as pd

    return pd.DataFrame(_core.outputs())
