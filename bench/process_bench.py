#!/usr/bin/python3
"""Whole `halfcar` processes: start-up time and peak resident memory.

startup: the median wall time of N runs (default 15) of each command, one after another,
    `/bin/true` beside them for scale. With --against OTHER (another halfcar executable, e.g.
    one built from an earlier commit) each round runs both, alternately, so that the machine's
    drift falls on both alike; the table then gives both medians and their ratio.
study: `halfcar run studies/seed_paper.json` (what scripts/main.sh runs after the build), the
    median of --study-runs whole runs (default 3), alternately with --against if given.
fit: `halfcar fit studies/fit_example.json` (3 loops x 2,000 samples, 2 starts), the median of
    --fit-runs whole runs (default 10) with the default figures (SVG), with `--plot-format png`
    and with `--no-plots`, the three run alternately, and each also by --against if given (its
    default figures are what that build draws by default: PNG before SVG became the default;
    `--plot-format png` only if it has the option). Every run must have drawn its figures.
memory: the peak resident set (ru_maxrss of the finished child) of one evaluate, a Monte Carlo
    of 200 realizations x 100 s and of 20 x 100 s (statistics are streamed, so memory must not
    grow with realizations), and sweeps of 2,000, 10,000 and 100,000 designs (their outputs go
    to the store and their rows to evaluations.csv as they come, so memory must not grow with
    the designs). --against runs each case with OTHER too.
    --no-long leaves out the 100,000-design sweep (about a minute per build).

Usage: /usr/bin/python3 bench/process_bench.py [startup|study|fit|memory|all] [--build build]
           [--runs 15] [--study-runs 3] [--fit-runs 10] [--against OTHER_HALFCAR] [--no-long]
"""
import argparse
import json
import os
import pathlib
import shutil
import statistics
import subprocess
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent


def run(argv, cwd):
    """Wall time [s] and peak RSS [kB] of one process (its output discarded)."""
    with tempfile.TemporaryFile() as err:  # a file, not a pipe: no child blocks on it
        start = time.perf_counter()
        child = subprocess.Popen(argv, cwd=cwd, stdout=subprocess.DEVNULL, stderr=err)
        _, status, usage = os.wait4(child.pid, 0)
        elapsed = time.perf_counter() - start
        code = child.returncode = os.waitstatus_to_exitcode(status)
        if code != 0:
            err.seek(0)
            message = err.read().decode(errors="replace").strip()
            raise SystemExit(f"{' '.join(map(str, argv))}: exit {code}: {message}")
    return elapsed, usage.ru_maxrss


def startup(halfcar, against, runs, scratch):
    seed = str(ROOT / "studies" / "seed_vehicle.json")
    commands = {
        "halfcar --help": ["--help"],
        "halfcar evaluate studies/seed_vehicle.json": ["evaluate", seed, "-o", str(scratch / "e.json")],
    }
    exes = {"this": halfcar}
    if against:
        exes["against"] = against
    times = {(name, which): [] for name in commands for which in exes}
    true_times = []
    for _ in range(runs):
        true_times.append(run(["/bin/true"], scratch)[0])
        for name, args in commands.items():
            for which, exe in exes.items():
                times[(name, which)].append(run([exe] + args, scratch)[0])
    print(f"median of {runs} whole processes [ms]; /bin/true {1e3 * statistics.median(true_times):.2f}")
    header = "| command | this |" + (" against | ratio |" if against else "")
    print(header)
    print("|---|---|" + ("---|---|" if against else ""))
    for name in commands:
        this = 1e3 * statistics.median(times[(name, "this")])
        line = f"| `{name}` | {this:.2f} |"
        if against:
            other = 1e3 * statistics.median(times[(name, "against")])
            line += f" {other:.2f} | {other / this:.2f} |"
        print(line)


def study(halfcar, against, runs, scratch):
    spec = str(ROOT / "studies" / "seed_paper.json")
    exes = {"this": halfcar}
    if against:
        exes["against"] = against
    times = {which: [] for which in exes}
    for _ in range(runs):
        for which, exe in exes.items():
            out = scratch / f"seed_paper_{which}"
            shutil.rmtree(out, ignore_errors=True)
            times[which].append(run([exe, "run", spec, "--out", str(out), "--quiet"], scratch)[0])
    this = statistics.median(times["this"])
    line = f"| `halfcar run studies/seed_paper.json` (median of {runs}) | {this:.2f} s |"
    if against:
        other = statistics.median(times["against"])
        line += f" {other:.2f} s | {other / this:.2f} |"
    print("| command | this |" + (" against | ratio |" if against else ""))
    print("|---|---|" + ("---|---|" if against else ""))
    print(line)


def fit(halfcar, against, runs, scratch):
    spec = str(ROOT / "studies" / "fit_example.json")
    variants = {"default figures": [], "`--plot-format png`": ["--plot-format", "png"],
                "`--no-plots`": ["--no-plots"]}
    exes = {"this": halfcar}
    if against:
        exes["against"] = against

    def has_format_option(exe):
        help_text = subprocess.run([exe, "fit", "--help"], capture_output=True, text=True).stdout
        return "--plot-format" in help_text

    formats = {which: has_format_option(exe) for which, exe in exes.items()}
    times = {(name, which): [] for name in variants for which in exes}
    for _ in range(runs):
        for name, extra in variants.items():
            for which, exe in exes.items():
                if extra[:1] == ["--plot-format"] and not formats[which]:
                    continue
                out = scratch / f"fit_{which}" / "fit.json"
                shutil.rmtree(out.parent, ignore_errors=True)
                times[(name, which)].append(run([exe, "fit", spec, "-o", str(out)] + extra, scratch)[0])
                drawn = sorted(p.name for p in out.parent.glob("fit_loop1.*"))
                if (extra != ["--no-plots"]) != bool(drawn):
                    raise SystemExit(f"{exe} fit {' '.join(extra)}: figures {drawn or 'missing'} "
                                     "(is gnuplot installed?)")
    print(f"`halfcar fit studies/fit_example.json`: median (range) of {runs} whole processes [s]")
    print("| figures | this |" + (" against | ratio |" if against else ""))
    print("|---|---|" + ("---|---|" if against else ""))
    for name in variants:
        t = times[(name, "this")]
        line = f"| {name} | {statistics.median(t):.3f} ({min(t):.3f}-{max(t):.3f}) |"
        o = times.get((name, "against"))
        if o:
            line += f" {statistics.median(o):.3f} | {statistics.median(o) / statistics.median(t):.2f} |"
        elif against:
            line += " | |"
        print(line)


def memory(halfcar, against, long_sweep, scratch):
    seed = json.loads((ROOT / "studies" / "seed_vehicle.json").read_text())

    def spec(name, extra):
        doc = dict(seed)
        doc.update(extra)
        path = scratch / f"{name}.json"
        path.write_text(json.dumps(doc))
        return str(path)

    def sweep(name, a, b):
        values = lambda n, lo, hi: [lo + (hi - lo) * i / (n - 1) for i in range(n)]
        return spec(name, {"name": name, "study": {"kind": "sweep", "variables": [
            {"path": "/control/preview_distance", "values": values(a, 0.0, 3.0)},
            {"path": "/road/speed", "values": values(b, 10.0, 30.0)}]}})

    # "{out}": where each build writes (a sweep's store must not serve the other's designs).
    cases = [
        ("evaluate", ["evaluate", str(ROOT / "studies" / "seed_vehicle.json"), "-o", "{out}/e.json"]),
        ("simulate 200 x 100 s", ["simulate", spec("mc200", {"monte_carlo": {"realizations": 200, "duration": 100}}),
                                  "-o", "{out}/s200.json", "--quiet"]),
        ("simulate 20 x 100 s", ["simulate", spec("mc20", {"monte_carlo": {"realizations": 20, "duration": 100}}),
                                 "-o", "{out}/s20.json", "--quiet"]),
        ("sweep of 2,000 designs", ["run", sweep("sweep2000", 40, 50), "-o", "{out}/w2000",
                                    "--quiet", "--no-plots"]),
        ("sweep of 10,000 designs", ["run", sweep("sweep10000", 100, 100), "-o", "{out}/w10000",
                                     "--quiet", "--no-plots"]),
    ]
    if long_sweep:
        cases.append(("sweep of 100,000 designs", ["run", sweep("sweep100000", 250, 400), "-o",
                                                   "{out}/w100000", "--quiet", "--no-plots"]))
    exes = [("this", halfcar)] + ([("against", against)] if against else [])
    for which, _ in exes:
        (scratch / which).mkdir()
    print("| run | " + " | ".join(f"{w}: wall [s] | {w}: peak RSS [MB]" for w, _ in exes) + " |")
    print("|---|" + "---|---|" * len(exes))
    for name, args in cases:
        line = f"| {name} |"
        for which, exe in exes:
            elapsed, rss = run([exe] + [a.replace("{out}", str(scratch / which)) for a in args], scratch)
            line += f" {elapsed:.2f} | {rss / 1024:.1f} |"
        print(line, flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("what", nargs="?", default="all",
                        choices=["startup", "study", "fit", "memory", "all"])
    parser.add_argument("--build", default=str(ROOT / "build"))
    parser.add_argument("--runs", type=int, default=15)
    parser.add_argument("--study-runs", type=int, default=3)
    parser.add_argument("--fit-runs", type=int, default=10)
    parser.add_argument("--against", help="another halfcar executable, run alternately")
    parser.add_argument("--no-long", action="store_true", help="memory: no 100,000-design sweep")
    args = parser.parse_args()
    halfcar = str(pathlib.Path(args.build) / "src" / "halfcar")
    if not os.access(halfcar, os.X_OK):
        raise SystemExit(f"--build: {halfcar} is not an executable (build first)")
    scratch = pathlib.Path(tempfile.mkdtemp(prefix="halfcar_process_bench_"))
    try:
        if args.what in ("startup", "all"):
            startup(halfcar, args.against, args.runs, scratch)
        if args.what in ("study", "all"):
            study(halfcar, args.against, args.study_runs, scratch)
        if args.what in ("fit", "all"):
            fit(halfcar, args.against, args.fit_runs, scratch)
        if args.what in ("memory", "all"):
            memory(halfcar, args.against, not args.no_long, scratch)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
