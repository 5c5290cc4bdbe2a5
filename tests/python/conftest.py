"""Fixtures of the pytest suite of the package tlmp (run by scripts/test on the test build):
the repository's worlds and the command line of the same build, for the round trips."""
import json
import os
import pathlib
import subprocess

import pytest

import tlmp

ROOT = pathlib.Path(__file__).resolve().parents[2]
WORLDS = ROOT / "experiments" / "worlds"
EXAMPLE1 = WORLDS / "example1.json"
EXAMPLE1_TASK = "F area1 & F area2 & F area3 & F area4"


def cli_path():
    """The tlmp executable beside the module: TLMP_CLI, else <build>/cli/tlmp of the build whose
    python/ directory tlmp was imported from."""
    if "TLMP_CLI" in os.environ:
        return pathlib.Path(os.environ["TLMP_CLI"])
    return pathlib.Path(tlmp.__file__).resolve().parents[2] / "cli" / "tlmp"


@pytest.fixture(scope="session")
def cli():
    path = cli_path()
    if not path.exists():
        pytest.skip(f"no command line at {path} (set TLMP_CLI)")

    def run(*args, expect=(0, 1)):
        """Runs tlmp; returns (exit status, stdout, the stderr message after 'tlmp: error: ')."""
        done = subprocess.run([str(path), *map(str, args)], capture_output=True, text=True, check=False)
        assert done.returncode in expect, done.stderr
        error = done.stderr
        if error.startswith("tlmp: error: "):
            error = error[len("tlmp: error: "):].rstrip("\n")
        return done.returncode, done.stdout, error

    def run_json(*args):
        status, out, _ = run(*args, "--json")
        return status, json.loads(out)

    run.json = run_json
    return run


@pytest.fixture(scope="session")
def example1():
    return tlmp.World.load(str(EXAMPLE1))
