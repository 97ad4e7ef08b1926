"""Shared fixtures: the repository's root and the `thrust` binary the results are held
against (built here with cargo unless THRUST_BIN names one)."""

import json
import math
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


def _target_dir() -> pathlib.Path:
    metadata = subprocess.run(
        ["cargo", "metadata", "--format-version", "1", "--no-deps"],
        cwd=ROOT,
        check=True,
        capture_output=True,
        text=True,
    )
    return pathlib.Path(json.loads(metadata.stdout)["target_directory"])


@pytest.fixture(scope="session")
def thrust_bin() -> pathlib.Path:
    named = os.environ.get("THRUST_BIN")
    if named:
        return pathlib.Path(named)
    subprocess.run(["cargo", "build", "-q", "-p", "thrust-cli"], cwd=ROOT, check=True)
    return _target_dir() / "debug" / "thrust"


@pytest.fixture(scope="session")
def cli(thrust_bin):
    """Runs `thrust ARGS...` in the repository's root and returns its standard output."""

    def run(*args: str) -> str:
        done = subprocess.run(
            [str(thrust_bin), *args],
            cwd=ROOT,
            capture_output=True,
            text=True,
            env={**os.environ, "THRUST_LIBRARY": str(ROOT / "target" / "no-user-library")},
        )
        assert done.returncode in (0, 1), done.stderr
        return done.stdout

    return run


@pytest.fixture(autouse=True)
def in_root(monkeypatch):
    """Relative paths resolve as they do for the binary, from the repository's root; the
    user library is an empty folder for both."""
    monkeypatch.chdir(ROOT)
    monkeypatch.setenv("THRUST_LIBRARY", str(ROOT / "target" / "no-user-library"))


def assert_same(actual, expected, path="$", rel=1e-12):
    """Equal structures, numbers equal to `rel` (relative, 1e-300 absolute)."""
    if isinstance(expected, dict):
        assert isinstance(actual, dict), path
        assert sorted(actual) == sorted(expected), f"{path}: keys differ"
        for key in expected:
            assert_same(actual[key], expected[key], f"{path}.{key}", rel)
    elif isinstance(expected, list):
        assert isinstance(actual, list) and len(actual) == len(expected), path
        for i, (a, e) in enumerate(zip(actual, expected)):
            assert_same(a, e, f"{path}[{i}]", rel)
    elif isinstance(expected, float) or isinstance(actual, float):
        assert isinstance(actual, (int, float)) and not isinstance(actual, bool), path
        assert math.isclose(actual, expected, rel_tol=rel, abs_tol=1e-300), (
            f"{path}: {actual!r} != {expected!r}"
        )
    else:
        assert actual == expected, f"{path}: {actual!r} != {expected!r}"
