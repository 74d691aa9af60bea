"""Shared fixtures of the Python tests: where the corpus, the CLI and the oracle are.

ctest sets TIGHTFIT_SCENES_DIR, TIGHTFIT_SOURCE_DIR, TIGHTFIT_BINARY_DIR and PYTHONPATH (the build
tree's package first); run by hand:
    PYTHONPATH=build/python TIGHTFIT_BINARY_DIR=build /usr/bin/python3 -m pytest python/tests
"""

import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("TIGHTFIT_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
SCENES_DIR = pathlib.Path(os.environ.get("TIGHTFIT_SCENES_DIR", SOURCE_DIR / "examples" / "scenes"))
BINARY_DIR = pathlib.Path(os.environ.get("TIGHTFIT_BINARY_DIR", SOURCE_DIR / "build"))
ORACLE = SOURCE_DIR / "tests" / "oracle" / "validate_path.py"


@pytest.fixture
def scenes_dir() -> pathlib.Path:
    return SCENES_DIR


@pytest.fixture
def cli() -> pathlib.Path:
    path = BINARY_DIR / "tightfit"
    assert path.is_file(), f"the CLI is not built at {path}"
    return path


def oracle_verdict(scene_file: pathlib.Path, path_file: pathlib.Path) -> tuple:
    """(exit code, verdict dict) of the independent checker tests/oracle/validate_path.py."""
    run = subprocess.run(["/usr/bin/python3", str(ORACLE), str(scene_file), str(path_file)],
                         capture_output=True, text=True, timeout=300)
    return run.returncode, json.loads(run.stdout.strip().splitlines()[-1])


def pythonpath_env() -> dict:
    """os.environ with PYTHONPATH naming the package as this process imported it (for subprocesses
    and the Dask workers)."""
    import tightfit

    package_parent = str(pathlib.Path(tightfit.__file__).resolve().parents[1])
    here = str(pathlib.Path(__file__).resolve().parent)
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([package_parent, here])
    return env
