# SPDX-License-Identifier: MIT
"""Exceptions raised by ltsg (docs/python.md, "Errors").

Every error about bad input names where it comes from, as the CLI does: ``file`` (a scenario
file, a model directory, a dataset, or an option such as ``--governor``), ``key`` (the scenario
key or field) and ``reason``. ``exit_code`` is the code the ``ltsg`` program exits with for the
same error (README "Exit codes").
"""


class Error(Exception):
    """Base class of every ltsg error."""

    exit_code = 1


class InputError(Error, ValueError):
    """Bad scenario, option or initial condition (CLI exit code 2)."""

    def __init__(self, message, file="", key="", reason="", exit_code=2):
        super().__init__(message)
        self.file = file
        self.key = key
        self.reason = reason or message
        self.exit_code = exit_code


class ModelError(InputError):
    """A learned-model directory that is missing, malformed or does not match its scenario (3)."""


class DatasetError(InputError):
    """A dataset file with the wrong schema or content (4)."""


class IoError(Error, OSError):
    """A file that cannot be read or written (5)."""

    exit_code = 5
