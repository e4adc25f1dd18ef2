"""The examples run: scipy.optimize finds the closed-form optimal passive damping, the
notebook-style script writes its figures."""
import os
import pathlib
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR

EXAMPLES = SOURCE_DIR / "examples"
sys.path.insert(0, str(EXAMPLES))


def test_scipy_minimize_finds_the_closed_form_optimal_damping():
    import optimal_damping
    found, closed_form, result = optimal_damping.optimal_front_damping()
    assert result.success, result.message
    # The minimum is flat (quadratic): 2e-3 of the damping is ~1e-6 of the objective.
    assert found == pytest.approx(closed_form, rel=2e-3)


def test_preview_sweep_script_writes_its_figures(tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, str(EXAMPLES / "preview_sweep.py"), str(tmp_path)],
                       capture_output=True, text=True, env=env, cwd=tmp_path, timeout=900)
    assert p.returncode == 0, p.stderr
    for png in ("preview_sweep.png", "pareto.png"):
        data = (tmp_path / png).read_bytes()
        assert data.startswith(b"\x89PNG") and len(data) > 10000, png
    assert "optimal preview" in p.stdout


def test_preview_sweep_runs_as_a_notebook(tmp_path, monkeypatch):
    # The script's cells as a notebook (examples/to_notebook.py), executed by a Jupyter kernel
    # (Debian: jupyter-nbconvert, python3-ipykernel) in a folder of its own.
    pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    pytest.importorskip("ipykernel")
    import to_notebook
    # The kernel inherits the environment: its own (inline) figures, not ctest's Agg.
    monkeypatch.delenv("MPLBACKEND", raising=False)
    monkeypatch.setenv("PYDEVD_DISABLE_FILE_VALIDATION", "1")
    monkeypatch.setenv("HALFCAR_SOURCE_DIR", str(SOURCE_DIR))
    import halfcar  # the package under test, wherever the kernel starts
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(
        [str(pathlib.Path(halfcar.__file__).resolve().parents[1])] +
        [os.path.abspath(p) for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]))
    nb = to_notebook.notebook_of(EXAMPLES / "preview_sweep.py")
    kinds = [cell.cell_type for cell in nb.cells]
    assert kinds[0] == "markdown" and kinds.count("code") >= 4
    nbclient.NotebookClient(nb, timeout=900, kernel_name="python3",
                            resources={"metadata": {"path": str(tmp_path)}}).execute()
    printed = "".join(out.get("text", "") for cell in nb.cells if cell.cell_type == "code"
                      for out in cell.outputs)
    assert "optimal preview" in printed and "non-dominated designs" in printed
    shown = [out for cell in nb.cells if cell.cell_type == "code" for out in cell.outputs
             if "image/png" in out.get("data", {})]
    assert len(shown) == 2  # the two figures, inline
    for png in ("preview_sweep.png", "pareto.png"):
        assert (tmp_path / png).read_bytes().startswith(b"\x89PNG"), png
