#!/usr/bin/env python3
"""Checks the layering of src/: a module includes only headers of modules it links.

The allowed edges come from the build itself: <build>/layers.json, written by CMake from the
halfcar_add_module() calls (module -> the modules and third-party targets it links). A
module may include its own headers, those of every module it reaches through its links, and
the headers of the third-party libraries among those links. Everything up to and including
`solver` must reach none of nlohmann-json, SQLite, CLI11, Ipopt, NLopt, pagmo2 or Ceres, and
only the MPI plugin `plugins/mpi` links MPI (so every other module builds without it).

Usage: check_layers.py LAYERS_JSON SRC_DIR      (exit 1 and one line per violation)
       check_layers.py --self-test              (the checker finds planted violations)
"""
import json
import pathlib
import re
import sys
import tempfile

# Third-party headers, by the first component of the include path (or the file name), and the
# CMake target that provides them.
THIRD_PARTY = {
    "Eigen": "Eigen3::Eigen",
    "unsupported": "Eigen3::Eigen",
    "boost": "Boost::headers",
    "nlohmann": "nlohmann_json::nlohmann_json",
    "sqlite3.h": "SQLite::SQLite3",
    "CLI": "CLI11::CLI11",
    "coin": "PkgConfig::IPOPT",
    "IpIpoptApplication.hpp": "PkgConfig::IPOPT",
    "IpTNLP.hpp": "PkgConfig::IPOPT",
    "nlopt.hpp": "NLopt::nlopt",
    "nlopt.h": "NLopt::nlopt",
    "pagmo": "Pagmo::pagmo",
    "ceres": "Ceres::ceres",
    "mpi.h": "MPI::MPI_CXX",
    "fftw3.h": "PkgConfig::FFTW3",
}
# What the solver core must never reach.
FORBIDDEN_IN_CORE = {"nlohmann_json::nlohmann_json", "SQLite::SQLite3", "CLI11::CLI11",
                     "PkgConfig::IPOPT", "NLopt::nlopt", "Pagmo::pagmo", "Ceres::ceres",
                     "MPI::MPI_CXX"}
CORE = ["base", "numerics", "model", "linearization", "control", "response", "solver"]

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)


def reach(modules, name):
    """Modules and libraries `name` links, transitively (itself included)."""
    seen, libs, todo = set(), set(), [name]
    while todo:
        m = todo.pop()
        if m in seen:
            continue
        seen.add(m)
        libs.update(modules[m]["libraries"])
        todo.extend(modules[m]["depends"])
    return seen, libs


def check(layers, src):
    modules = layers["modules"]
    problems = []
    for name in CORE:
        if name in modules:
            bad = reach(modules, name)[1] & FORBIDDEN_IN_CORE
            if bad:
                problems.append(f"{name}: the solver core links {', '.join(sorted(bad))}")
    for name in modules:
        if "MPI::MPI_CXX" in modules[name]["libraries"] and name != "plugins/mpi":
            problems.append(f"{name}: links MPI::MPI_CXX, which only the MPI plugin `plugins/mpi` may link")
    for name in modules:
        reached, libs = reach(modules, name)
        folder = src / name
        for path in sorted(folder.rglob("*")):
            if path.suffix not in (".h", ".cc") or "tools" in path.relative_to(folder).parts:
                continue
            for kind, target in INCLUDE.findall(path.read_text()):
                where = f"{path.relative_to(src)}: #include {kind}{target}{'>' if kind == '<' else kind}"
                first = target.split("/")[0]
                if kind == '"':
                    if "/" not in target:
                        problems.append(f"{where}: project headers are included by module path")
                    elif first in modules and first not in reached:
                        problems.append(f"{where}: module {name} does not link {first}")
                    elif first not in modules and first != "generated":
                        if not (src / target).exists():
                            problems.append(f"{where}: no such module header")
                elif first in THIRD_PARTY or target in THIRD_PARTY:
                    needed = THIRD_PARTY.get(first) or THIRD_PARTY[target]
                    if needed not in libs:
                        problems.append(f"{where}: module {name} does not link {needed}")
    return problems


def self_test():
    """Plants one violation of each kind and checks that every one is reported."""
    layers = {"modules": {
        "base": {"depends": [], "libraries": []},
        "solver": {"depends": ["base"], "libraries": ["Eigen3::Eigen"]},
        "spec": {"depends": ["solver"], "libraries": ["nlohmann_json::nlohmann_json"]},
    }}
    files = {
        "base/ok.h": '#include <vector>\n',
        "solver/ok.cc": '#include "solver/ok.h"\n#include "base/ok.h"\n#include <Eigen/Core>\n',
        "solver/ok.h": '#pragma once\n',
        "solver/upward.cc": '#include "spec/reader.h"\n',          # includes a higher module
        "solver/json.cc": '#include <nlohmann/json.hpp>\n',        # a library it does not link
        "spec/reader.h": '#include "solver/ok.h"\n#include <nlohmann/json.hpp>\n',
        "spec/bare.cc": '#include "reader.h"\n',                    # not by module path
    }
    with tempfile.TemporaryDirectory() as tmp:
        src = pathlib.Path(tmp)
        for rel, text in files.items():
            (src / rel).parent.mkdir(parents=True, exist_ok=True)
            (src / rel).write_text(text)
        found = check(layers, src)
        layers["modules"]["solver"]["libraries"].append("Ceres::ceres")
        found_core = check(layers, src)
        layers["modules"]["spec"]["libraries"].append("MPI::MPI_CXX")
        found_mpi = check(layers, src)
    expected = ["solver/upward.cc: #include \"spec/reader.h\": module solver does not link spec",
                "solver/json.cc: #include <nlohmann/json.hpp>: module solver does not link "
                "nlohmann_json::nlohmann_json",
                "spec/bare.cc: #include \"reader.h\": project headers are included by module path"]
    missing = [e for e in expected if e not in found]
    if len(found) != len(expected):
        missing.append(f"expected exactly {len(expected)} findings, got {found}")
    if not any("the solver core links Ceres::ceres" in p for p in found_core):
        missing.append("a core module linking Ceres was not reported")
    if not any(p.startswith("spec: links MPI::MPI_CXX") for p in found_mpi):
        missing.append("a module other than plugins/mpi linking MPI was not reported")
    for m in missing:
        print("self-test: not reported: " + m)
    return 1 if missing else 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    layers = json.loads(pathlib.Path(argv[1]).read_text())
    problems = check(layers, pathlib.Path(argv[2]))
    for p in problems:
        print(p)
    if not problems:
        print(f"layers: {len(layers['modules'])} modules, every include follows a link")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
