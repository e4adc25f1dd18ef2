#!/usr/bin/python3
"""Writes a notebook-style script (cells start with `# %%`, markdown cells with
`# %% [markdown]`) as a Jupyter notebook: a .ipynb file with the same cells.

Usage: /usr/bin/python3 examples/to_notebook.py examples/preview_sweep.py [OUT.ipynb]
(default: the script's name with .ipynb, in the current directory). Needs nbformat (Debian:
python3-nbformat, which jupyter-nbconvert brings).
"""
import pathlib
import sys

import nbformat


def cells_of(text):
    """(kind, source) of each cell of a `# %%` script; text before the first marker is code."""
    cells, kind, lines = [], "code", []

    def close():
        source = "\n".join(lines).strip("\n")
        if source:
            cells.append((kind, source))

    for line in text.splitlines():
        if line.startswith("# %%"):
            close()
            kind = "markdown" if "[markdown]" in line else "code"
            lines = []
        elif kind == "markdown":
            lines.append(line[2:] if line.startswith("# ") else line.lstrip("#"))
        else:
            lines.append(line)
    close()
    return cells


def notebook_of(script):
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    nb.cells = [nbformat.v4.new_markdown_cell(source) if kind == "markdown"
                else nbformat.v4.new_code_cell(source)
                for kind, source in cells_of(pathlib.Path(script).read_text())]
    return nb


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    script = pathlib.Path(sys.argv[1])
    out = pathlib.Path(sys.argv[2]) if len(sys.argv) == 3 else pathlib.Path(script.stem + ".ipynb")
    nbformat.write(notebook_of(script), out)
    print(out)


if __name__ == "__main__":
    main()
