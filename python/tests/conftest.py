# The Python module's tests (docs/python.md, docs/testing.md): run by ctest
# as `python3 -m pytest python/tests` with PYTHONPATH=build/python and
# SHADEDIFF_CLI the shadediff binary the same build made (the CLI's JSON is
# what the module's dicts must equal).
import json
import os
import subprocess

import pytest


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("SHADEDIFF_CLI")
    if not path:
        pytest.fail("SHADEDIFF_CLI must name the shadediff binary (ctest sets it)")

    def run(*args, expect=0):
        p = subprocess.run([path, *map(str, args)], capture_output=True, text=True)
        assert p.returncode == expect, p.stderr
        return p
    return run


@pytest.fixture(scope="session")
def repo():
    return os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def read_json(path):
    with open(path) as f:
        return json.load(f)
