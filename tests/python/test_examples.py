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
