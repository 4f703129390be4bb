"""Shared fixtures of the Python package's tests (run by ctest: python_continuum_planner).

ctest sets PYTHONPATH to build/python and CONTINUUM_CLI to the continuum-plan binary; the
tests that compare against the CLI are skipped when it is not given.
"""

import json
import os
import subprocess

import pytest

import continuum_planner as cp

# Fewer FK samples than the default 4 M keep each map build well under a second; the CLI gets
# the same number so that both plan on the same map.
REACH_SAMPLES = 200_000


@pytest.fixture(scope="session")
def arm():
    return cp.ArmModel()


@pytest.fixture(scope="session")
def cli():
    """Runs continuum-plan with arguments; returns (exit code, stdout, stderr)."""
    path = os.environ.get("CONTINUUM_CLI")
    if not path or not os.path.exists(path):
        pytest.skip("CONTINUUM_CLI (the continuum-plan binary) not given")

    def run(*args):
        done = subprocess.run([path, *map(str, args)], capture_output=True, text=True, timeout=300)
        return done.returncode, done.stdout, done.stderr

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    """Runs continuum-plan with --json and returns (exit code, parsed stdout)."""

    def run(*args):
        code, out, err = cli(*args, "--json")
        return code, (json.loads(out) if out.strip() else None), err

    return run
