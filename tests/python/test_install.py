"""`cmake --install` puts an importable package into the interpreter's package directory."""
import os
import pathlib
import subprocess
import sys

import pytest

from conftest import STUDIES


def test_cmake_install_puts_an_importable_package(tmp_path):
    build = os.environ.get("HALFCAR_BUILD_DIR")
    if not build:
        pytest.skip("HALFCAR_BUILD_DIR is not set")
    cmake = os.environ.get("HALFCAR_CMAKE", "cmake")
    subprocess.run([cmake, "--install", build, "--component", "python", "--prefix", tmp_path],
                   check=True, capture_output=True)
    site = pathlib.Path(os.environ["HALFCAR_PYTHON_INSTALL_DIR"])
    site = site if site.is_absolute() else tmp_path / site
    assert (site / "halfcar" / "__init__.py").exists()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    code = ("import halfcar, sys; r = halfcar.evaluate(sys.argv[1]); "
            "print(halfcar.__file__); print(r['rms']['front']['tyre_deflection'])")
    p = subprocess.run([sys.executable, "-c", code, str(STUDIES / "seed_vehicle.json")],
                       capture_output=True, text=True, env=env, cwd=tmp_path, check=True)
    where, value = p.stdout.split()
    assert where.startswith(str(site))
    assert 0.004 < float(value) < 0.0045
