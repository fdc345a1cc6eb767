# SPDX-License-Identifier: MIT
"""Exceptions raised by ltsg (docs/python.md, "Errors").

Every error about bad input names where it comes from, as the CLI does: ``file`` (a scenario
file, a model directory, a dataset, or an option such as ``--governor``), ``key`` (the scenario
key or field) and ``reason``. ``exit_code`` is the code the ``ltsg`` program exits with for the
same error (README "Exit codes").
"""

from typing import Any


class Error(Exception):
    """Base class of every ltsg error."""

    exit_code = 1


class InputError(Error, ValueError):
    """Bad scenario, option or initial condition (CLI exit code 2)."""

    def __init__(self, message: str, file: str = "", key: str = "", reason: str = "",
                 exit_code: int = 2) -> None:
        super().__init__(message)
        self.file = file
        self.key = key
        self.reason = reason or message
        self.exit_code = exit_code


class ModelError(InputError):
    """A learned-model directory that is missing, malformed or does not match its scenario (3)."""


class DatasetError(InputError):
    """A dataset file with the wrong schema or content (4)."""


def integer(name: str, value: Any, lo: int = 0, hi: int = 2**64 - 1) -> int:
    """``value`` as an int in [lo, hi], exactly: a float (1.5, or even 2.0), a bool or a string
    is refused, never truncated, and so is a value outside the range (never saturated).
    Raises InputError naming ``name``."""
    import operator
    if isinstance(value, bool):
        raise InputError(f"{name}: expected an integer, got a bool", name, "", "expected an integer")
    try:
        v = operator.index(value)  # int and numpy integers; not float, str
    except TypeError:
        raise InputError(f"{name}: expected an integer in [{lo}, {hi}], got {value!r}", name, "",
                         "expected an integer") from None
    if not lo <= v <= hi:
        raise InputError(f"{name}: {v} is out of range: expected an integer in [{lo}, {hi}]",
                         name, "", "out of range")
    return v


class IoError(Error, OSError):
    """A file that cannot be read or written (5)."""

    exit_code = 5
