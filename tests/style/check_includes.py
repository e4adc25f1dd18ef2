#!/usr/bin/env python3
"""Every include block of the tree in the order of .clang-format: the file's own header, then
C system headers, the C++ standard library, third-party libraries and halfcar's own, each group
sorted. Runs clang-format on the lines from the first #include to the last only, so nothing
else of a file is judged.

Usage: check_includes.py [--fix] ROOT        (exit 1 and a line per file out of order)
"""
import argparse
import pathlib
import re
import subprocess
import sys

DIRS = ("src", "tests", "bench", "fuzz", "python", "examples")
INCLUDE = re.compile(r"^\s*#\s*include\b")


def include_range(lines):
    """1-based first and last line of the includes, or None."""
    found = [i + 1 for i, line in enumerate(lines) if INCLUDE.match(line)]
    return (found[0], found[-1]) if found else None


def formatted(root, path, first, last):
    return subprocess.run(
        ["clang-format", f"--style=file:{root / '.clang-format'}", f"--lines={first}:{last}",
         f"--assume-filename={path}", str(path)],
        check=True, capture_output=True, text=True).stdout


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--fix", action="store_true", help="rewrite the files in order")
    parser.add_argument("root")
    args = parser.parse_args()
    root = pathlib.Path(args.root).resolve()
    bad = []
    for d in DIRS:
        for path in sorted((root / d).rglob("*")):
            if path.suffix not in (".h", ".cc") or "corpus" in path.parts:
                continue
            text = path.read_text()
            span = include_range(text.splitlines())
            if not span:
                continue
            out = formatted(root, path, *span)
            if out != text:
                bad.append(path.relative_to(root))
                if args.fix:
                    path.write_text(out)
    for path in bad:
        print(f"{path}: includes out of the order of .clang-format" +
              (" (fixed)" if args.fix else " (tests/style/check_includes.py --fix . rewrites them)"))
    sys.exit(0 if args.fix or not bad else 1)


if __name__ == "__main__":
    main()
