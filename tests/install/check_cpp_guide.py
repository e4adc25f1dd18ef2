#!/usr/bin/env python3
"""Checks that docs/cpp.md shows every file of examples/cpp as it is.

The guide quotes each example after a line linking it, `[examples/cpp/NAME](...)`; the code
block that follows must be the file, byte for byte, and every file of examples/cpp must be
quoted once. tests/install builds and runs the files themselves against an installed tree, so
what the guide shows compiles and runs.

Usage: check_cpp_guide.py SOURCE_DIR      (exit 1 and one line per difference)
       check_cpp_guide.py --self-test     (the checker finds planted differences)
"""
import pathlib
import re
import sys
import tempfile

QUOTE = re.compile(r"\[examples/cpp/([^\]]+)\]\([^)]*\)[^\n]*\n+```[a-z]*\n(.*?)```", re.S)


def check(root):
    guide = (root / "docs" / "cpp.md").read_text()
    files = {p.name: p.read_text() for p in sorted((root / "examples" / "cpp").iterdir())
             if p.is_file()}
    problems, quoted = [], {}
    for name, block in QUOTE.findall(guide):
        quoted[name] = quoted.get(name, 0) + 1
        if name not in files:
            problems.append(f"docs/cpp.md quotes examples/cpp/{name}, which does not exist")
        elif block != files[name]:
            problems.append(f"docs/cpp.md: the quote of examples/cpp/{name} differs from the file")
    for name in files:
        if quoted.get(name, 0) != 1:
            problems.append(f"docs/cpp.md quotes examples/cpp/{name} {quoted.get(name, 0)} times "
                            "(expected once)")
    return problems


def self_test():
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        (root / "docs").mkdir()
        (root / "examples" / "cpp").mkdir(parents=True)
        (root / "examples" / "cpp" / "a.cc").write_text("int main() { return 0; }\n")
        (root / "examples" / "cpp" / "b.cc").write_text("int b;\n")
        (root / "docs" / "cpp.md").write_text(
            "# Guide\n[examples/cpp/a.cc](../examples/cpp/a.cc):\n\n"
            "```cpp\nint main() { return 1; }\n```\n"  # differs from a.cc; b.cc is missing
            "[examples/cpp/c.cc](../examples/cpp/c.cc)\n```cpp\nx\n```\n")  # no such file
        found = check(root)
    expected = ["docs/cpp.md: the quote of examples/cpp/a.cc differs from the file",
                "docs/cpp.md quotes examples/cpp/c.cc, which does not exist",
                "docs/cpp.md quotes examples/cpp/b.cc 0 times (expected once)"]
    missing = [e for e in expected if e not in found]
    for m in missing:
        print("self-test: not reported: " + m)
    if len(found) != len(expected):
        print(f"self-test: expected {len(expected)} findings, got {found}")
        return 1
    return 1 if missing else 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    problems = check(pathlib.Path(argv[1]))
    for p in problems:
        print(p)
    if not problems:
        print("docs/cpp.md quotes every file of examples/cpp as it is")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
