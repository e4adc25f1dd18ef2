#!/usr/bin/env python3
"""The output tables of docs/spec.md and docs/simulation.md against the program's output table.

Each document holds, between the lines
    <!-- halfcar outputs --command C -->
    <!-- end of halfcar outputs -->
exactly what `halfcar outputs --command C` prints. --check (the ctest) fails naming the
document and the first line that differs; --update rewrites the sections.

Usage: output_tables.py --halfcar build/src/halfcar [--check | --update] DOC.md ...
"""
import argparse
import re
import subprocess
import sys

BEGIN = re.compile(r"^<!-- halfcar outputs --command (\w+) -->$")
END = "<!-- end of halfcar outputs -->"


def table(halfcar, command):
    return subprocess.run([halfcar, "outputs", "--command", command], check=True,
                          capture_output=True, text=True).stdout.splitlines()


def rewrite(halfcar, lines):
    """The document's lines with every section as the program prints it, and the sections."""
    out, sections, i = [], [], 0
    while i < len(lines):
        out.append(lines[i])
        m = BEGIN.match(lines[i])
        i += 1
        if not m:
            continue
        start = i
        while i < len(lines) and lines[i] != END:
            i += 1
        if i == len(lines):
            raise SystemExit(f"a section begun at line {start} has no '{END}'")
        generated = table(halfcar, m.group(1))
        sections.append((start + 1, m.group(1), lines[start:i], generated))
        out.extend(generated)
    return out, sections


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--halfcar", required=True)
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true", help="the default")
    mode.add_argument("--update", action="store_true")
    parser.add_argument("docs", nargs="+")
    args = parser.parse_args()
    failed = False
    for doc in args.docs:
        lines = open(doc, encoding="utf-8").read().splitlines()
        new, sections = rewrite(args.halfcar, lines)
        if not sections:
            print(f"{doc}: no '<!-- halfcar outputs --command ... -->' section")
            failed = True
            continue
        if args.update:
            open(doc, "w", encoding="utf-8").write("\n".join(new) + "\n")
            continue
        for start, command, have, want in sections:
            if have == want:
                continue
            failed = True
            for k in range(max(len(have), len(want))):
                a = have[k] if k < len(have) else "(nothing)"
                b = want[k] if k < len(want) else "(nothing)"
                if a != b:
                    print(f"{doc}:{start + k}: the {command} output table differs from "
                          f"`halfcar outputs --command {command}`:\n  doc:     {a}\n  program: {b}\n"
                          f"(tests/docs/output_tables.py --update rewrites it)")
                    break
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
