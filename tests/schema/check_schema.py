#!/usr/bin/python3
"""Keeps docs/spec.schema.json and the C++ readers from drifting apart.

  (a) every shipped studies/*.json (and the specs the program wrote into results/) is valid
      under the sub-schema of its kind and under the whole schema;
  (b) each class of bad input the readers reject, made by mutating a shipped file, is rejected
      by the schema AND by the halfcar executable with exit code 2 (and the program's message
      names the expected JSON path, so that a case cannot pass for the wrong reason);
  (c) valid variations are accepted by both (exit code 0).

Uses only Debian's python3-jsonschema. The schema's extension keyword "x-halfcar-order"
(orderings between values, see the schema's description) is implemented here.

  check_schema.py --schema docs/spec.schema.json --studies studies --halfcar build/src/halfcar
  check_schema.py --schema docs/spec.schema.json --validate FILE... [--kind design|study|fit]
"""
import argparse
import copy
import glob
import json
import os
import subprocess
import sys
import tempfile
import time

import jsonschema
from jsonschema import validators
from jsonschema.exceptions import ValidationError

EXIT_INPUT_ERROR = 2
EXIT_INFEASIBLE = 5
DEFS = {"design": "design_document", "study": "study_document", "fit": "fit_document"}


# ---------------------------------------------------------------- the extension keyword

def _is_number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _resolve(instance, term):
    """A number, a JSON Pointer relative to `instance`, or a list of pointers to sum."""
    if _is_number(term):
        return term
    if isinstance(term, list):
        values = [_resolve(instance, t) for t in term]
        return None if any(v is None for v in values) else sum(values)
    node = instance
    for token in term.split("/")[1:]:
        token = token.replace("~1", "/").replace("~0", "~")
        if isinstance(node, dict) and token in node:
            node = node[token]
        elif isinstance(node, list) and token.isdigit() and int(token) < len(node):
            node = node[int(token)]
        else:
            return None
    return node if _is_number(node) else None


def _term_text(term):
    return " + ".join(term) if isinstance(term, list) else str(term)


def _order(validator, rules, instance, schema):
    for left, op, right in rules:
        a, b = _resolve(instance, left), _resolve(instance, right)
        if a is None or b is None:
            continue
        if not (a < b if op == "<" else a <= b):
            yield ValidationError(f"{_term_text(left)} = {a!r} is not {op} "
                                  f"{_term_text(right)} = {b!r}")


Validator = validators.extend(jsonschema.Draft202012Validator, {"x-halfcar-order": _order})


def check_order_rules(schema):
    """The extension keyword's own syntax (a meta-schema check for it)."""
    problems = []

    def term_ok(t):
        return (_is_number(t) or (isinstance(t, str) and t.startswith("/"))
                or (isinstance(t, list) and t and all(isinstance(p, str) and p.startswith("/")
                                                      for p in t)))

    def walk(node, where):
        if isinstance(node, dict):
            rules = node.get("x-halfcar-order", [])
            for rule in rules if isinstance(rules, list) else [rules]:
                if not (isinstance(rule, list) and len(rule) == 3 and rule[1] in ("<", "<=")
                        and term_ok(rule[0]) and term_ok(rule[2])):
                    problems.append(f"{where}: malformed x-halfcar-order rule {rule!r}")
            for k, v in node.items():
                walk(v, f"{where}/{k}")
        elif isinstance(node, list):
            for i, v in enumerate(node):
                walk(v, f"{where}/{i}")

    walk(schema, "#")
    return problems


# ---------------------------------------------------------------- schema helpers

def kind_of(doc):
    if isinstance(doc, dict) and "study" in doc:
        return "study"
    if isinstance(doc, dict) and "loops" in doc:
        return "fit"
    return "design"


def sub_schema(schema, definition):
    """The whole schema with its top-level dispatch replaced by one definition."""
    s = {k: v for k, v in schema.items() if k not in ("if", "then", "else")}
    s["$ref"] = "#/$defs/" + definition
    return s


def errors_of(validator, doc):
    out = []
    for e in sorted(validator.iter_errors(doc), key=lambda e: list(e.absolute_path)):
        where = "/" + "/".join(str(p) for p in e.absolute_path)
        out.append(f"{where}: {e.message[:300]}")
    return out


# ---------------------------------------------------------------- JSON Pointer edits

def _split(pointer):
    return [t.replace("~1", "/").replace("~0", "~") for t in pointer.split("/")[1:]]


def _parent(doc, pointer):
    tokens = _split(pointer)
    node = doc
    for t in tokens[:-1]:
        node = node[int(t)] if isinstance(node, list) else node[t]
    last = tokens[-1]
    return node, (int(last) if isinstance(node, list) and last != "-" else last)


def S(pointer, value):
    """Set (or add) the value at `pointer`."""
    def edit(doc):
        node, key = _parent(doc, pointer)
        if isinstance(node, list) and key == "-":
            node.append(copy.deepcopy(value))
        else:
            node[key] = copy.deepcopy(value)
    edit.pointer = pointer
    return edit


def D(pointer):
    """Delete the key at `pointer`."""
    def edit(doc):
        node, key = _parent(doc, pointer)
        del node[key]
    edit.pointer = pointer
    return edit


# ---------------------------------------------------------------- cases

class Case:
    def __init__(self, label, source, *edits, command=None, expect=None):
        self.label, self.source, self.edits = label, source, edits
        self.command = command        # halfcar subcommand; default by the document's kind
        # Substring the program's error must contain: by default the first edit's pointer.
        self.expect = expect if expect is not None else (edits[0].pointer if edits else None)


def bad_cases():
    V = "seed_vehicle.json"
    P = "comfort_vs_road_holding.json"   # pareto, ipopt
    O = "preview_per_speed.json"         # optimize, nlopt, for_each
    W = "seed_paper.json"                # sweep, figures, monte_carlo figures and block
    F = "fit_example.json"
    mc = "/monte_carlo/"
    return [
        # --- design spec: missing keys, unknown keys, wrong types
        Case("missing vehicle/sprung_mass", V, D("/vehicle/sprung_mass")),
        Case("missing road block", V, D("/road")),
        Case("missing bouc_wen n", V, D("/vehicle/front/bouc_wen/n")),
        Case("missing rear spring stiffness (no from_fit)", V, D("/vehicle/rear/stiffness")),
        Case("missing weights for preview_lqr", V, D("/control/weights")),
        Case("missing weights/rear", V, D("/control/weights/rear")),
        Case("missing control_force weight", V, D("/control/weights/front/control_force")),
        Case("unknown key in an axle", V, S("/vehicle/front/dampng", 1000)),
        Case("unknown top-level key", V, S("/vehicles", {})),
        Case("description is not part of a design spec", V, S("/description", "x")),
        Case("unknown key in road", V, S("/road/roughnes", 1e-5)),
        Case("unknown key in weights", V, S("/control/weights/front/q", 1)),
        Case("unknown key in linearization", V, S("/linearization", {"tol": 1e-8}),
             expect="/linearization/tol"),
        Case("speed as a string", V, S("/road/speed", "20")),
        Case("wheelbase_preview as a number", V, S("/control/wheelbase_preview", 1)),
        Case("axle as an array", V, S("/vehicle/front", [])),
        Case("vehicle as null", V, S("/vehicle", None)),
        Case("from_fit as a number", V, S("/vehicle/front/from_fit", 3)),
        Case("from_fit empty", V, S("/vehicle/front/from_fit", "")),
        Case("max_iterations not an integer", V, S("/linearization", {"max_iterations": 10.5}),
             expect="/linearization/max_iterations"),
        # --- design spec: ranges
        Case("sprung_mass 0", V, S("/vehicle/sprung_mass", 0)),
        Case("pitch_inertia negative", V, S("/vehicle/pitch_inertia", -1)),
        Case("unsprung_mass 0", V, S("/vehicle/front/unsprung_mass", 0)),
        Case("cg_distance 0", V, S("/vehicle/rear/cg_distance", 0)),
        Case("tyre_stiffness 0", V, S("/vehicle/front/tyre_stiffness", 0)),
        Case("stiffness 0", V, S("/vehicle/rear/stiffness", 0)),
        Case("damping negative", V, S("/vehicle/front/damping", -5)),
        Case("alpha 1.5", V, S("/vehicle/front/alpha", 1.5)),
        Case("alpha negative", V, S("/vehicle/rear/alpha", -0.1)),
        Case("bouc_wen A 0", V, S("/vehicle/front/bouc_wen/A", 0)),
        Case("bouc_wen n 0.5", V, S("/vehicle/front/bouc_wen/n", 0.5)),
        Case("bouc_wen beta + gamma < 0", V, S("/vehicle/rear/bouc_wen/gamma", -0.6),
             expect="/vehicle/rear/bouc_wen"),
        Case("roughness 0", V, S("/road/roughness", 0)),
        Case("speed 0", V, S("/road/speed", 0)),
        Case("speed negative", V, S("/road/speed", -20)),
        Case("control_force weight 0", V, S("/control/weights/front/control_force", 0)),
        Case("tyre_deflection weight negative", V, S("/control/weights/rear/tyre_deflection", -1)),
        Case("suspension_stroke weight negative", V, S("/control/weights/front/suspension_stroke", -1)),
        Case("negative weights are checked for passive too", V, S("/control/law", "passive"),
             S("/control/weights/front/tyre_deflection", -1),
             expect="/control/weights/front/tyre_deflection"),
        Case("preview_distance negative", V, S("/control/preview_distance", -1)),
        Case("preview_distance negative for passive too", V, S("/control/preview_distance", -1),
             S("/control/law", "passive")),
        Case("unknown control law", V, S("/control/law", "lqr")),
        Case("anderson_mixing 1.5", V, S("/linearization", {"anderson_mixing": 1.5}),
             expect="/linearization/anderson_mixing"),
        Case("anderson_mixing 0", V, S("/linearization", {"anderson_mixing": 0}),
             expect="/linearization/anderson_mixing"),
        Case("linearization damping 0", V, S("/linearization", {"damping": 0}),
             expect="/linearization/damping"),
        Case("tolerance 0.1", V, S("/linearization", {"tolerance": 0.1}),
             expect="/linearization/tolerance"),
        Case("tolerance 1e-16", V, S("/linearization", {"tolerance": 1e-16}),
             expect="/linearization/tolerance"),
        Case("max_iterations 0", V, S("/linearization", {"max_iterations": 0}),
             expect="/linearization/max_iterations"),
        Case("max_iterations 100001", V, S("/linearization", {"max_iterations": 100001}),
             expect="/linearization/max_iterations"),
        Case("anderson_depth 11", V, S("/linearization", {"anderson_depth": 11}),
             expect="/linearization/anderson_depth"),
        Case("unknown linearization method", V, S("/linearization", {"method": "broyden"}),
             expect="/linearization/method"),
        # --- monte_carlo block (read by simulate and by run)
        Case("monte_carlo realizations 1", W, S(mc + "realizations", 1)),
        Case("monte_carlo realizations 1.5", W, S(mc + "realizations", 1.5)),
        Case("monte_carlo jitter 1.0", W, S(mc + "jitter", 1.0)),
        Case("monte_carlo jitter negative", W, S(mc + "jitter", -0.1)),
        Case("monte_carlo unknown actuator", W, S(mc + "actuator", "semi_active")),
        Case("monte_carlo duration 0", W, S(mc + "duration", 0)),
        Case("monte_carlo duration 2e6", W, S(mc + "duration", 2e6)),
        Case("monte_carlo time_step 0.2", W, S(mc + "time_step", 0.2)),
        Case("monte_carlo transient negative", W, S(mc + "transient", -1)),
        Case("monte_carlo seed negative", W, S(mc + "seed", -1)),
        Case("monte_carlo frequencies 0", W, S(mc + "frequencies", 0)),
        Case("monte_carlo cutoff_frequency 0", W, S(mc + "cutoff_frequency", 0)),
        Case("monte_carlo threads 2000", W, S(mc + "threads", 2000)),
        Case("monte_carlo unknown key", W, S(mc + "steps", 1000)),
        Case("monte_carlo not an object", W, S("/monte_carlo", [])),
        Case("monte_carlo realizations 1 (simulate)", V, S("/monte_carlo", {"realizations": 1}),
             command="simulate", expect="/monte_carlo/realizations"),
        Case("monte_carlo jitter 1.0 (simulate)", V, S("/monte_carlo", {"jitter": 1.0}),
             command="simulate", expect="/monte_carlo/jitter"),
        # --- study document
        Case("study: missing name", W, D("/name")),
        Case("study: empty name", W, S("/name", "")),
        Case("study: name with a slash", W, S("/name", "a/b")),
        Case("study: name not a string", W, S("/name", 7)),
        Case("study: base not a string", W, S("/base", 5)),
        Case("study: unknown top-level key", W, S("/figures", [])),
        Case("study: missing study block", W, D("/study"), expect="/study"),
        Case("study: unknown kind", W, S("/study/kind", "grid")),
        Case("study: unknown key in the study block", W, S("/study/variabels", [])),
        Case("study: threads -1", W, S("/study/threads", -1)),
        Case("study: threads 257", W, S("/study/threads", 257)),
        Case("study: no variables", W, S("/study/variables", [])),
        Case("study: unknown variable path", W, S("/study/variables/0/path", "/road/sped")),
        Case("study: a field of strings with numbers for values", W,
             S("/study/variables/0/path", "/control/law"), expect="/study/variables/0/values/0"),
        Case("study: a road class that is none", W, S("/study/variables/0/path", "/road/iso8608_class"),
             S("/study/variables/0/values", ["C", "I"]), expect="/study/variables/0/values/1"),
        Case("study: an unknown Pareto plot range", P, S("/study/pareto/plot_range", "some")),
        Case("fitted_from with a checksum that is none", V,
             S("/vehicle/front/fitted_from", {"file": "fit.json", "sha256": "abc"})),
        Case("fitted_from without its file", V,
             S("/vehicle/front/fitted_from", {"sha256": "a" * 64}), expect="/vehicle/front/fitted_from"),
        Case("study: sweep value the design rejects", W, S("/study/variables/0/values/1", -20)),
        Case("study: sweep values empty", W, S("/study/variables/1/values", [])),
        Case("study: sweep variable with bounds", W, S("/study/variables/0/lower", 1)),
        Case("study: unknown sweep mode", W, S("/study/mode", "random")),
        Case("study: optimizer block in a sweep", W, S("/study/optimizer", {})),
        Case("study: for_each in a sweep", W, S("/study/for_each", {"path": "/road/speed", "values": [5]})),
        Case("study: figure name with a space", W, S("/study/figures/0/name", "fig 2")),
        Case("study: figure y_scale 0", W, S("/study/figures/1/y_scale", 0)),
        Case("study: figure y not a pointer", W, S("/study/figures/0/y", "performance_index")),
        Case("study: figure unknown key", W, S("/study/figures/0/colour", "red")),
        Case("study: series_values without series", W, D("/study/figures/0/series"),
             expect="/study/figures/0/series_values"),
        Case("study: monte_carlo figure y outside /rms", W,
             S("/study/monte_carlo/figures/0/y", "/performance_index")),
        Case("study: monte_carlo figures empty", W, S("/study/monte_carlo/figures", [])),
        Case("study: monte_carlo x_values empty", W, S("/study/monte_carlo/x_values", [])),
        Case("study: monte_carlo x value the design rejects", W,
             S("/study/monte_carlo/x_values/0", 0)),
        Case("study: optimizer starts 0", P, S("/study/optimizer/starts", 0)),
        Case("study: optimizer starts 1001", P, S("/study/optimizer/starts", 1001)),
        Case("study: unknown optimizer library", P, S("/study/optimizer/library", "scipy")),
        Case("study: unknown gradient method", P, S("/study/optimizer/gradient", "adjoint")),
        Case("study: algorithm with ipopt", P, S("/study/optimizer/algorithm", "LN_COBYLA")),
        Case("study: unknown NLopt algorithm", O, S("/study/optimizer/algorithm", "LN_FOO")),
        Case("study: AUGLAG without a subsidiary algorithm", O,
             S("/study/optimizer/algorithm", "AUGLAG")),
        Case("study: subsidiary algorithm where none is taken", O,
             S("/study/optimizer/algorithm", "LN_COBYLA:LN_BOBYQA")),
        Case("study: relative_tolerance 1", P, S("/study/optimizer/relative_tolerance", 1)),
        Case("study: constraint_tolerance 0", P, S("/study/optimizer/constraint_tolerance", 0)),
        Case("study: max_evaluations 0", P, S("/study/optimizer/max_evaluations", 0)),
        Case("study: max_time negative", P, S("/study/optimizer/max_time", -1)),
        Case("study: optimizer seed negative", P, S("/study/optimizer/seed", -1)),
        Case("study: verbose not a boolean", P, S("/study/optimizer/verbose", 1)),
        Case("study: unknown optimizer key", P, S("/study/optimizer/tolerance", 1e-6)),
        Case("study: pareto points 1", P, S("/study/pareto/points", 1)),
        Case("study: pareto unknown method", P, S("/study/pareto/method", "moead")),
        Case("study: pareto generations 0", P, S("/study/pareto/generations", 0)),
        Case("study: pareto seed negative", P, S("/study/pareto/seed", -1)),
        Case("study: pareto unknown key", P, S("/study/pareto/reference_point", [1, 1])),
        Case("study: pareto with one objective", P, D("/study/objectives/1"),
             expect="/study/objectives"),
        Case("study: pareto with four objectives", P,
             S("/study/objectives/-", {"metric": "/rms/rear/tyre_deflection"}),
             S("/study/objectives/-", {"metric": "/rms/front/control_force"}),
             expect="/study/objectives"),
        Case("study: for_each in a pareto study", P,
             S("/study/for_each", {"path": "/road/speed", "values": [5]})),
        Case("study: figures in a pareto study", P, S("/study/figures", [])),
        Case("study: verify correct in a sweep", W, S("/study/verify", {"correct": True}),
             expect="/study/verify/correct"),
        Case("study: verify relative tolerance above 1", P,
             S("/study/verify", {"tolerance": {"relative": 2}}), expect="/study/verify/tolerance/relative"),
        Case("study: verify max_iterations 0", O, S("/study/verify", {"correct": True, "max_iterations": 0}),
             expect="/study/verify/max_iterations"),
        Case("study: verify unknown key", O, S("/study/verify", {"corect": True}),
             expect="/study/verify/corect"),
        Case("study: verify monte_carlo realizations 1", O,
             S("/study/verify", {"monte_carlo": {"realizations": 1}}),
             expect="/study/verify/monte_carlo/realizations"),
        Case("study: optimize with two objectives", O,
             S("/study/objectives/-", {"metric": "/rms/front/control_force"}),
             expect="/study/objectives"),
        Case("study: optimize without objectives", O, D("/study/objectives"),
             expect="/study/objectives"),
        Case("study: mode in an optimize study", O, S("/study/mode", "grid")),
        Case("study: optimization variable with values", O, S("/study/variables/0/values", [1])),
        Case("study: lower == upper", O, S("/study/variables/0/lower", 8),
             expect="/study/variables/0"),
        Case("study: lower > upper", O, S("/study/variables/0/lower", 9),
             expect="/study/variables/0"),
        Case("study: initial outside the bounds", O, S("/study/variables/0/initial", 9)),
        Case("study: log scale with lower 0", O, S("/study/variables/1/lower", 0)),
        Case("study: unknown variable scale", O, S("/study/variables/0/scale", "ln")),
        Case("study: bound the design rejects", O, S("/study/variables/0/lower", -1)),
        Case("study: missing upper bound", O, D("/study/variables/0/upper")),
        Case("study: unknown objective sense", O, S("/study/objectives/0/sense", "minimize")),
        Case("study: objective metric not a pointer", O,
             S("/study/objectives/0/metric", "rms/body/heave_acceleration")),
        Case("study: constraint without min or max", O, D("/study/constraints/0/max"),
             expect="/study/constraints/0"),
        Case("study: constraint min > max", O, S("/study/constraints/0/min", 0.01),
             expect="/study/constraints/0"),
        Case("study: constraint scale 0", O, S("/study/constraints/0/scale", 0)),
        Case("study: constraints not an array", O, S("/study/constraints", {})),
        Case("study: for_each values empty", O, S("/study/for_each/values", [])),
        Case("study: for_each value the design rejects", O, S("/study/for_each/values/0", 0)),
        Case("study: for_each unknown path", O, S("/study/for_each/path", "/road/velocity"),
             expect="/study/for_each/values/0"),   # the design rejects the key per value
        # --- study document: the design, merged over base
        Case("study: unknown law in a patch", O, S("/control", {"law": "lqr"}),
             expect="/control/law"),
        Case("study: negative damping in a patch", O, S("/vehicle", {"front": {"damping": -1}}),
             expect="/vehicle/front/damping"),
        Case("study: unknown key in a patch", O, S("/road", {"sped": 20}), expect="/road/sped"),
        Case("study: null deletes a required key", O, S("/road", {"speed": None}),
             expect="/road/speed"),
        Case("study: null design block", O, S("/linearization", None)),
        Case("study: passive law keeps weights unless deleted, weights then checked", O,
             S("/control", {"law": "passive", "weights": {"front": {"control_force": 0}}}),
             expect="/control/weights/front/control_force"),
        Case("study without base: missing sprung_mass", "inline:" + O, D("/vehicle/sprung_mass")),
        Case("study without base: missing road", "inline:" + O, D("/road"), expect="/road"),
        Case("study without base: null required key", "inline:" + O,
             S("/vehicle/front/stiffness", None), expect="/vehicle/front/stiffness"),
        # --- fit spec
        Case("fit: bounds lower > upper", F, S("/bounds/n", [4, 1])),
        Case("fit: bounds lower == upper", F, S("/bounds/n", [2, 2])),
        Case("fit: bounds of one number", F, S("/bounds/n", [1])),
        Case("fit: bounds not an array", F, S("/bounds/n", "1,4")),
        Case("fit: bounds alpha above 1", F, S("/bounds/alpha", [0, 1.5])),
        Case("fit: bounds stiffness negative", F, S("/bounds/stiffness", [-1, 5])),
        Case("fit: bounds n below 1", F, S("/bounds/n", [0.5, 4])),
        Case("fit: bounds on a fixed parameter", F, S("/bounds/A", [0.5, 2])),
        Case("fit: bounds on initial_z", F, S("/bounds/initial_z", [-1, 1])),
        Case("fit: unknown loss type", F, S("/loss", {"type": "l2", "scale": 1}),
             expect="/loss/type"),
        Case("fit: huber loss without scale", F, S("/loss", {"type": "huber"}),
             expect="/loss/scale"),
        Case("fit: loss none with a scale", F, S("/loss", {"type": "none", "scale": 5}),
             expect="/loss/scale"),
        Case("fit: loss scale 0", F, S("/loss", {"type": "cauchy", "scale": 0}),
             expect="/loss/scale"),
        Case("fit: loss without type", F, S("/loss", {"scale": 5}), expect="/loss/type"),
        Case("fit: unknown parameter in fixed", F, S("/fixed/k", 1)),
        Case("fit: fixed n 0.5", F, D("/bounds"), S("/fixed/n", 0.5), expect="/fixed/n"),
        Case("fit: fixed A 0", F, S("/fixed/A", 0)),
        Case("fit: fixed alpha 2", F, S("/fixed/alpha", 2)),
        Case("fit: fixed damping negative", F, S("/fixed/damping", -1)),
        Case("fit: guess for a fixed parameter", F, S("/initial", {"A": 1})),
        Case("fit: guess outside its bounds", F, S("/initial", {"n": 5}), expect="/initial/n"),
        Case("fit: guess outside the default bounds", F, D("/bounds"), S("/initial", {"n": 11}),
             expect="/initial/n"),
        Case("fit: guess alpha above 1", F, S("/initial", {"alpha": 1.2}), expect="/initial/alpha"),
        Case("fit: guess initial_z", F, S("/initial", {"initial_z": 0}), expect="/initial/initial_z"),
        Case("fit: everything fixed", F, D("/bounds"),
             S("/fixed", {"stiffness": 2e4, "alpha": 0.5, "damping": 800, "A": 1, "beta": 700,
                          "gamma": 2100, "n": 1.5, "force_offset": 15, "initial_z": 0}),
             expect="/fixed"),
        Case("fit: starts 0", F, S("/starts", 0)),
        Case("fit: starts 51", F, S("/starts", 51)),
        Case("fit: starts 1.5", F, S("/starts", 1.5)),
        Case("fit: max_iterations 0", F, S("/max_iterations", 0)),
        Case("fit: max_iterations 10001", F, S("/max_iterations", 10001)),
        Case("fit: unknown key", F, S("/tolerance", 1e-8)),
        Case("fit: no loops", F, S("/loops", []), expect="/loops"),
        Case("fit: missing loops", F, D("/loops"), command="fit", expect="/loops"),
        Case("fit: loop without file", F, D("/loops/0/file")),
        Case("fit: loop with an empty file name", F, S("/loops/0/file", "")),
        Case("fit: unknown key in a loop", F, S("/loops/0/columns", ["t", "x", "F"])),
        Case("fit: column name not a string", F, S("/loops/1/force", 3)),
    ]


def good_cases(fit_result_file):
    V = "seed_vehicle.json"
    small = "small:seed_paper.json"     # seed_paper.json reduced to one design, no figures
    O = "preview_per_speed.json"
    P = "comfort_vs_road_holding.json"
    F = "fit_example.json"
    short_mc = {"realizations": 2, "duration": 2, "transient": 1, "frequencies": 100,
                "cutoff_frequency": 50}
    return [
        Case("shipped seed_vehicle.json", V),
        Case("passive law without weights", V, S("/control", {"law": "passive"})),
        Case("passive law keeping weights and preview keys", V, S("/control/law", "passive")),
        Case("plain LQR (no preview)", V, S("/control/preview_distance", 0),
             S("/control/wheelbase_preview", False)),
        Case("every linearization key", V,
             S("/linearization", {"method": "damped", "tolerance": 1e-9, "max_iterations": 500,
                                  "damping": 0.7, "anderson_mixing": 0.5, "anderson_depth": 3})),
        Case("integer settings written as 200.0", V,
             S("/linearization", {"max_iterations": 200.0, "anderson_depth": 4.0})),
        Case("name and monte_carlo blocks (evaluate skips monte_carlo)", V, S("/name", "seed"),
             S("/monte_carlo", {"realizations": 4, "duration": 10, "time_step": 0.002,
                                "transient": 1, "seed": 7, "frequencies": 500,
                                "cutoff_frequency": 50, "jitter": 0,
                                "actuator": "semi_active_clipped", "threads": 1})),
        Case("from_fit with a damping override", V,
             S("/vehicle/front", {"cg_distance": 1.011, "unsprung_mass": 40,
                                  "tyre_stiffness": 175500, "from_fit": fit_result_file,
                                  "damping": 1500})),
        Case("simulate with a short monte_carlo block", V, S("/monte_carlo", short_mc),
             command="simulate"),
        Case("small sweep", small),
        Case("sweep over the road class and the control law", small,
             S("/study/variables", [{"path": "/road/iso8608_class", "values": ["B", "C"]},
                                    {"path": "/control/law", "values": ["passive", "preview_lqr"]},
                                    {"path": "/road/speed", "values": [20]}]),
             S("/study/figures", [{"name": "f", "x": "/road/speed", "series": "/control/law",
                                   "series_values": ["preview_lqr"],
                                   "y": "/rms/front/suspension_stroke"}]),
             S("/study/threads", 0)),
        Case("Monte Carlo figures over the actuator law", small,
             S("/study/monte_carlo", {"x": "/road/speed", "x_values": [20],
                                      "series": "/monte_carlo/actuator",
                                      "series_values": ["active", "semi_active_clipped"],
                                      "figures": [{"name": "mc", "y": "/rms/front/control_force"}]}),
             S("/monte_carlo", short_mc)),
        Case("a spring inline with its fit's provenance, a study's marks", V,
             S("/vehicle/front/fitted_from", {"file": "/x/fit.json", "sha256": "0" * 64}),
             S("/feasible", False), S("/constraint_violation", 0.25)),
        Case("sweep with every optional key", small,
             S("/study/mode", "points"), S("/study/threads", 1),
             S("/study/variables/-", {"path": "/control/preview_distance", "values": [2]}),
             S("/study/objectives", [{"metric": "/rms/body/heave_acceleration", "sense": "max"}]),
             S("/study/constraints", [{"metric": "/rms/front/suspension_stroke", "min": 0,
                                       "max": 1, "scale": 0.01}]),
             S("/study/figures", [{"name": "f", "title": "t", "x": "/road/speed",
                                   "series": "/control/preview_distance", "series_values": [2],
                                   "y": "/performance_index", "x_label": "V [m/s]",
                                   "y_label": "J", "series_label": "P_d [m]", "y_scale": 2}]),
             S("/study/monte_carlo", {"x": "/road/speed", "x_values": [20],
                                      "series": "/control/preview_distance",
                                      "series_values": [2], "psd_figure": "psd",
                                      "figures": [{"name": "mc", "title": "t",
                                                   "y": "/rms/front/suspension_stroke",
                                                   "x_label": "V", "y_label": "s",
                                                   "series_label": "P_d", "y_scale": 1000}]}),
             S("/monte_carlo", short_mc)),
        Case("study with base and merge-patch deletions", small,
             S("/control", {"law": "passive", "weights": None, "preview_distance": None}),
             S("/vehicle", {"front": {"damping": 1500}}),
             S("/linearization", {"method": "damped", "tolerance": None})),
        Case("study without base", "inline:" + small,
             S("/control/wheelbase_preview", None)),
        Case("study without base, from_fit axle", "inline:" + small,
             S("/vehicle/rear", {"cg_distance": 1.803, "unsprung_mass": 35.5,
                                 "tyre_stiffness": 175500, "from_fit": fit_result_file,
                                 "alpha": None})),
        Case("optimize with every optimizer key", O,
             S("/study/for_each/values", [20]),
             S("/study/variables", [{"path": "/control/preview_distance", "lower": 0,
                                     "upper": 8, "initial": 1, "scale": "linear"}]),
             S("/study/optimizer", {"library": "nlopt", "algorithm": "AUGLAG:LN_COBYLA",
                                    "relative_tolerance": 1e-3, "constraint_tolerance": 1e-4,
                                    "max_evaluations": 6, "max_time": 60, "starts": 2,
                                    "seed": 3, "verbose": False}),
             S("/study/threads", 1)),
        Case("pareto by nsga2", P,
             S("/study/variables", [{"path": "/vehicle/front/damping", "lower": 500,
                                     "upper": 3000}]),
             S("/study/pareto", {"method": "nsga2", "points": 4, "seed": 2, "generations": 1,
                                 "plot_range": "all"}),
             S("/study/objectives/0/sense", "min")),
        Case("fit with loss, guess and small budget", F,
             S("/loss", {"type": "huber", "scale": 20}),
             S("/initial", {"stiffness": 20000, "alpha": 0.5, "n": 1.5, "damping": 800}),
             S("/starts", 1), S("/max_iterations", 3)),
        Case("fit with fixed initial_z, loss none, default bounds", F, D("/bounds"),
             S("/loss", {"type": "none"}), S("/fixed", {"A": 1, "initial_z": 0}),
             S("/starts", 1), S("/max_iterations", 3)),
    ]


# ---------------------------------------------------------------- running

class Checker:
    def __init__(self, args, schema):
        self.args, self.schema = args, schema
        self.whole = Validator(schema)
        self.by_kind = {k: Validator(sub_schema(schema, d)) for k, d in DEFS.items()}
        self.fit_result = Validator(sub_schema(schema, "fit_result"))
        self.failures = []
        self.tmp = tempfile.mkdtemp(prefix="halfcar_schema_")
        self.count = 0
        self.seconds = 0.0
        self.sources = {}
        for path in sorted(glob.glob(os.path.join(args.studies, "*.json"))):
            with open(path) as f:
                self.sources[os.path.basename(path)] = self.absolutize(json.load(f))

    def absolutize(self, doc):
        """Relative file references resolved against the studies folder, so that a mutated
        copy in a temporary folder reads the same files."""
        doc = copy.deepcopy(doc)
        root = os.path.abspath(self.args.studies)
        if kind_of(doc) == "study" and isinstance(doc.get("base"), str):
            doc["base"] = os.path.join(root, doc["base"])
        if kind_of(doc) == "fit":
            for loop in doc.get("loops", []):
                loop["file"] = os.path.normpath(os.path.join(root, loop["file"]))
        return doc

    def source(self, name):
        """A shipped document; "small:" reduces a sweep to one design without figures,
        "inline:" replaces a study's base by the base's design blocks."""
        if name.startswith("inline:"):
            doc = self.source(name[len("inline:"):])
            with open(doc.pop("base")) as f:
                base = json.load(f)
            for block in ("vehicle", "road", "control", "linearization"):
                if block in base:
                    own = doc.get(block, {})
                    doc[block] = copy.deepcopy(base[block])
                    doc[block].update(own)
            return doc
        if name.startswith("small:"):
            doc = self.source(name[len("small:"):])
            doc["study"] = {"kind": "sweep", "variables": [{"path": "/road/speed", "values": [20]}]}
            return doc
        return copy.deepcopy(self.sources[name])

    def fail(self, label, why):
        self.failures.append(label)
        print(f"FAIL {label}: {why}")

    def halfcar(self, command, doc):
        self.count += 1
        work = os.path.join(self.tmp, f"case{self.count:03d}")
        os.makedirs(work)
        spec = os.path.join(work, "input.json")
        with open(spec, "w") as f:
            json.dump(doc, f, indent=1)
        argv = {
            "evaluate": ["evaluate", spec, "-o", os.path.join(work, "out.json")],
            "simulate": ["simulate", spec, "-o", os.path.join(work, "out.json"), "--quiet"],
            "run": ["run", spec, "--no-plots", "-q", "--out", os.path.join(work, "out")],
            "fit": ["fit", spec, "-o", os.path.join(work, "out.json"), "--no-plots"],
        }[command]
        start = time.monotonic()
        try:
            p = subprocess.run([self.args.halfcar] + argv, capture_output=True, text=True,
                               timeout=self.args.timeout, cwd=work)
        except subprocess.TimeoutExpired:
            return None, f"no answer within {self.args.timeout} s (input {spec})"
        self.seconds = time.monotonic() - start
        return p.returncode, (p.stderr.strip() or p.stdout.strip()) + f" (input {spec})"

    def build(self, case):
        doc = self.source(case.source)
        for edit in case.edits:
            edit(doc)
        kind = kind_of(self.source(case.source))
        command = case.command or {"design": "evaluate", "study": "run", "fit": "fit"}[kind]
        return doc, kind, command

    def shipped(self):
        kinds = set()
        for name, doc in self.sources.items():
            kind = kind_of(doc)
            kinds.add(kind)
            for label, validator in ((f"{kind} sub-schema", self.by_kind[kind]),
                                     ("whole schema", self.whole)):
                errors = errors_of(validator, doc)
                if errors:
                    self.fail(f"shipped {name} ({label})", "; ".join(errors[:5]))
                else:
                    print(f"ok   shipped {name} is valid ({label})")
            for other, validator in self.by_kind.items():
                if other != kind and not errors_of(validator, doc):
                    self.fail(f"shipped {name}", f"also valid as a {other} document")
        for kind in DEFS:
            if kind not in kinds:
                self.fail("shipped studies", f"no {kind} document in {self.args.studies}")
        if self.args.results:
            for path in sorted(glob.glob(os.path.join(self.args.results, "*", "best_design.json"))):
                with open(path) as f:
                    errors = errors_of(self.by_kind["design"], json.load(f))
                label = os.path.relpath(path, self.args.results)
                if errors:
                    self.fail(f"results/{label}", "; ".join(errors[:5]))
                else:
                    print(f"ok   results/{label} is a valid design spec")
            for path in sorted(glob.glob(os.path.join(self.args.results, "*", "fit.json"))):
                with open(path) as f:
                    result = json.load(f)
                label = os.path.relpath(path, self.args.results)
                errors = errors_of(self.fit_result, result)
                errors += errors_of(self.by_kind["fit"], self.absolutize(result.get("spec", {})))
                if errors:
                    self.fail(f"results/{label}", "; ".join(errors[:5]))
                else:
                    print(f"ok   results/{label}: from_fit blocks and echoed spec are valid")

    def bad(self, case):
        doc, kind, command = self.build(case)
        errors = errors_of(self.by_kind[kind], doc)
        whole = errors_of(self.whole, doc)
        code, message = self.halfcar(command, doc)
        problems = []
        if not errors:
            problems.append(f"the {kind} schema accepts it")
        if not whole:
            problems.append("the whole schema accepts it")
        if code != EXIT_INPUT_ERROR:
            problems.append(f"halfcar {command} exited {code}, expected {EXIT_INPUT_ERROR}: {message}")
        elif case.expect and case.expect not in message:
            problems.append(f"halfcar's error does not name {case.expect}: {message}")
        if problems:
            self.fail(f"bad: {case.label}", "; ".join(problems))
        else:
            print(f"ok   bad: {case.label}")
            if self.args.verbose:
                print(f"       schema: {errors[0]}\n       halfcar {command} "
                      f"({self.seconds:.2f} s): {message.splitlines()[0]}")

    def good(self, case):
        doc, kind, command = self.build(case)
        errors = errors_of(self.by_kind[kind], doc) + errors_of(self.whole, doc)
        code, message = self.halfcar(command, doc)
        problems = []
        if errors:
            problems.append("the schema rejects it: " + "; ".join(errors[:5]))
        # 5: a study that ran to its end without a design meeting its constraints (the input
        # is valid; what it asks for is not reachable).
        if code not in (0, EXIT_INFEASIBLE):
            problems.append(f"halfcar {command} exited {code}: {message}")
        if problems:
            self.fail(f"good: {case.label}", "; ".join(problems))
        else:
            print(f"ok   good: {case.label}")
            if self.args.verbose:
                print(f"       halfcar {command}: exit 0 in {self.seconds:.2f} s")


def validate_files(args, schema):
    """--validate: report every schema violation of the given files."""
    bad = 0
    for path in args.validate:
        with open(path) as f:
            doc = json.load(f)
        kind = args.kind or kind_of(doc)
        errors = errors_of(Validator(sub_schema(schema, DEFS[kind])), doc)
        for e in errors:
            print(f"{path}: {e}")
        if errors:
            bad += 1
        else:
            print(f"{path}: valid {kind} document")
    return 1 if bad else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--schema", required=True)
    parser.add_argument("--studies", help="folder of the shipped input files")
    parser.add_argument("--halfcar", help="the halfcar executable")
    parser.add_argument("--results", help="folder of shipped results (optional)")
    parser.add_argument("--timeout", type=float, default=120, help="seconds per halfcar run")
    parser.add_argument("--validate", nargs="+", metavar="FILE", help="only validate FILEs")
    parser.add_argument("--kind", choices=sorted(DEFS), help="with --validate: document kind")
    parser.add_argument("-v", "--verbose", action="store_true")
    args = parser.parse_args()

    with open(args.schema) as f:
        schema = json.load(f)
    try:
        jsonschema.Draft202012Validator.check_schema(schema)
    except jsonschema.exceptions.SchemaError as e:
        print(f"FAIL the schema is not a valid draft 2020-12 schema: {e.message}")
        return 1
    problems = check_order_rules(schema)
    for p in problems:
        print(f"FAIL {p}")
    if problems:
        return 1
    if args.validate:
        return validate_files(args, schema)
    if not (args.studies and args.halfcar):
        parser.error("--studies and --halfcar are required unless --validate is given")

    args.halfcar = os.path.abspath(args.halfcar)   # halfcar runs in a temporary folder
    checker = Checker(args, schema)
    fit_result = os.path.join(checker.tmp, "spring_fit.json")
    with open(fit_result, "w") as f:
        json.dump({"suspension": {"stiffness": 17500, "alpha": 0.2, "damping": 1620},
                   "bouc_wen": {"A": 1.5, "beta": 0.5, "gamma": 0.5, "n": 1},
                   "version": "written by check_schema.py"}, f)
    with open(fit_result) as f:
        errors = errors_of(checker.fit_result, json.load(f))
    if errors:
        checker.fail("fit result of the from_fit cases", "; ".join(errors))

    checker.shipped()
    for case in bad_cases():
        checker.bad(case)
    for case in good_cases(fit_result):
        checker.good(case)

    total = checker.count
    if checker.failures:
        print(f"\n{len(checker.failures)} case(s) failed ({total} halfcar runs; inputs kept in "
              f"{checker.tmp}):")
        for label in checker.failures:
            print(f"  {label}")
        return 1
    print(f"\nall cases passed ({total} halfcar runs)")
    subprocess.run(["rm", "-rf", checker.tmp], check=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
