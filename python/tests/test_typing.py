# SPDX-License-Identifier: MIT
# The Python API's types (python/ltsg/*.py annotations, python/ltsg/_core.pyi for the
# extension), checked by mypy (Debian python3-mypy): the package itself under python/mypy.ini,
# a user's script that must pass, and misuses that must each be one error.
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE = os.path.dirname(HERE)  # python/: holds ltsg/ and mypy.ini


def mypy(tmp_path, *paths):
    pytest.importorskip("mypy")
    env = dict(os.environ, MYPYPATH=PACKAGE)
    return subprocess.run([sys.executable, "-m", "mypy", "--config-file",
                           os.path.join(PACKAGE, "mypy.ini"), "--cache-dir",
                           str(tmp_path / "cache"), *paths],
                          capture_output=True, text=True, env=env, cwd=PACKAGE, check=False)


def test_the_package_and_a_users_script_type_check(tmp_path):
    r = mypy(tmp_path, "ltsg", os.path.join(HERE, "typing", "usage.py"))
    assert r.returncode == 0, r.stdout + r.stderr


def test_misuses_are_type_errors(tmp_path):
    misuse = os.path.join(HERE, "typing", "misuse.py")
    r = mypy(tmp_path, misuse)
    expected = [n for n, line in enumerate(open(misuse, encoding="utf-8"), 1) if "# E:" in line]
    found = sorted({int(line.split(":")[1]) for line in r.stdout.splitlines()
                    if line.split(":")[0].endswith("misuse.py") and ": error:" in line})
    assert found == expected, r.stdout
