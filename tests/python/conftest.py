"""Shared by the Python tests: the CLI they compare against, the source tree, exact tree
comparison. ctest sets HALFCAR_BINARY, HALFCAR_SOURCE_DIR and PYTHONPATH (the build tree's
package)."""
import json
import math
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("HALFCAR_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
STUDIES = SOURCE_DIR / "studies"
RESULTS = SOURCE_DIR / "results"


@pytest.fixture(scope="session")
def binary():
    path = os.environ.get("HALFCAR_BINARY")
    if not path:
        pytest.skip("HALFCAR_BINARY (the halfcar executable) is not set")
    return path


class Cli:
    def __init__(self, binary):
        self.binary = binary

    def run(self, *args, cwd=None):
        """(exit code, stdout, stderr) of `halfcar ARGS`."""
        p = subprocess.run([self.binary, *map(str, args)], capture_output=True, text=True,
                           cwd=cwd, timeout=1800)
        return p.returncode, p.stdout, p.stderr

    def json(self, *args, cwd=None):
        code, out, err = self.run(*args, cwd=cwd)
        assert code == 0, err
        return json.loads(out)

    def error(self, *args, cwd=None):
        """(exit code, the message after `halfcar <command>: error: ` or `solver failed: `)."""
        code, _, err = self.run(*args, cwd=cwd)
        line = err.strip().splitlines()[-1]
        for marker in (": error: ", ": solver failed: "):
            if marker in line:
                return code, line.split(marker, 1)[1]
        return code, line


@pytest.fixture(scope="session")
def cli(binary):
    return Cli(binary)


def assert_same(a, b, path="", skip=()):
    """Equal trees with equal types: floats bit for bit (NaN equals NaN), keys and order of
    lists alike. `skip` names JSON Pointers not compared (wall times)."""
    if path in skip:
        return
    if isinstance(a, dict):
        assert isinstance(b, dict), path
        assert sorted(a) == sorted(b), (path, sorted(set(a) ^ set(b)))
        for k in a:
            assert_same(a[k], b[k], f"{path}/{k}", skip)
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            assert_same(x, y, f"{path}/{i}", skip)
    elif isinstance(a, float):
        assert type(b) is float, (path, a, b)
        assert a == b or (math.isnan(a) and math.isnan(b)), (path, a, b)
    else:
        assert type(a) is type(b) and a == b, (path, a, b)


def write_json(path, document):
    path = pathlib.Path(path)
    path.write_text(json.dumps(document))
    return path
