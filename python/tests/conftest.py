"""Shared data and programs, found as the C++ tests find them: the PA1
folder is $CISCAL_DATA_DIR (default <repo>/../shared/data/pa1), the real
recording and the NDI sample sit beside it; pivot_app is $CISCAL_PIVOT_APP.
Tests whose data or program is missing are skipped."""

import json
import os
import subprocess

import pytest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__))))


def pa1_dir():
    return os.environ.get("CISCAL_DATA_DIR") or os.environ.get(
        "CISCAL_DATA_DIR_DEFAULT") or os.path.join(REPO, "..", "shared",
                                                    "data", "pa1")


def need(path):
    if not os.path.exists(path):
        pytest.skip("missing " + path)
    return path


@pytest.fixture
def real_dir():
    return need(os.path.join(pa1_dir(), "..", "real", "sksurgery-pivot-1151"))


@pytest.fixture
def ndi_csv():
    return need(os.path.join(pa1_dir(), "..", "formats",
                             "ndi-tooltracker-two-tools.csv"))


@pytest.fixture
def pa1_root():
    root = os.path.join(pa1_dir(), "pa1-debug-c")
    need(root + "-empivot.txt")
    return root


def program(name):
    """Runs the program with flags; returns its stdout (exit 0 required)."""
    app = os.environ.get("CISCAL_" + name.upper(), "")
    if not app or not os.path.exists(app):
        pytest.skip("no " + name + " (CISCAL_" + name.upper() + ")")

    def run(*flags):
        done = subprocess.run([app] + list(flags), capture_output=True,
                              text=True, check=False)
        assert done.returncode == 0, done.stderr
        return done.stdout

    return run


@pytest.fixture
def pivot_app():
    return program("pivot_app")


@pytest.fixture
def register_app():
    return program("register_app")


@pytest.fixture
def repo_data():
    """The repository's own synthetic data (data/)."""
    return os.path.join(REPO, "data")


def app_json(pivot_app, *flags):
    return json.loads(pivot_app("--format=json", *flags))
