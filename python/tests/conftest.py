# SPDX-License-Identifier: MIT
# Fixtures of the Python module's tests (run by CTest: python/CMakeLists.txt sets LTSG_CLI and
# LTSG_SOURCE_DIR, and PYTHONPATH to <build>/python).
import json
import os
import subprocess

import pytest

import ltsg

SOURCE_DIR = os.environ.get("LTSG_SOURCE_DIR",
                            os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
LEO = os.path.join(SOURCE_DIR, "scenarios", "leo.toml")

# summary.json keys that are wall-clock measurements (excluded from identity checks).
TIMING_KEYS = {"update_time_mean_s", "update_time_max_s", "time_breakdown_s"}


def without_timings(d):
    if isinstance(d, dict):
        return {k: without_timings(v) for k, v in d.items()
                if k not in TIMING_KEYS and k != "time_s"}
    return d


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("LTSG_CLI")
    if not path or not os.path.exists(path):
        pytest.skip("LTSG_CLI (the ltsg program of this build) is not set")
    return path


@pytest.fixture(scope="session")
def leo():
    """The LEO scenario, its model built once for the session."""
    return ltsg.load_scenario(LEO)


def run_cli(cli, *args, cwd=None):
    r = subprocess.run([cli, *args], capture_output=True, text=True, cwd=cwd, check=False)
    assert r.returncode == 0, r.stderr
    return r


def read_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)
