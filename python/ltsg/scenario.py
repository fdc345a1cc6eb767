# SPDX-License-Identifier: MIT
"""Scenarios: TOML files (README "Scenario file format"), overrides and dictionaries."""

import json
import math
import os
import tomllib

from typing import Any, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from . import _core
from .errors import InputError, integer

PathLike = Union[str, "os.PathLike[str]"]
Array = npt.NDArray[np.float64]
# Overrides: {"dotted.key": value} or ["dotted.key=VALUE", ...] (validated like --set).
Overrides = Union[Mapping[str, Any], Sequence[str], None]


def _toml_value(key: str, value: Any) -> str:
    """A Python value in TOML syntax, as ``--set KEY=VALUE`` takes it."""
    if hasattr(value, "tolist"):  # numpy scalars and arrays
        value = value.tolist()
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(key, v) for v in value) + "]"
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{k} = {_toml_value(key, v)}" for k, v in value.items()) + " }"
    raise InputError(f"{key}: cannot write a {type(value).__name__} as a TOML value", "", key,
                     f"cannot write a {type(value).__name__} as a TOML value")


def _override_list(overrides: Overrides) -> list[str]:
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        return [f"{k}={_toml_value(k, v)}" for k, v in overrides.items()]
    return [str(o) for o in overrides]  # already "key=value"


def _to_toml(table: Mapping[str, Any], prefix: str = "") -> str:
    """A nested dict as TOML text: scalars of a table first, then its sub-tables."""
    lines = []
    for k, v in table.items():
        if not isinstance(v, dict):
            lines.append(f"{k} = {_toml_value(prefix + k, v)}")
    for k, v in table.items():
        if isinstance(v, dict):
            lines.append(f"\n[{prefix}{k}]")
            lines.append(_to_toml(v, f"{prefix}{k}."))
    return "\n".join(lines)


class Scenario:
    """A validated scenario. Immutable; its closed-loop model and certificate are built on first
    use and shared by every mission, campaign and governor made from it.

    Build one with :func:`load_scenario`, :meth:`from_dict` or :meth:`from_toml`; derive another
    with :meth:`with_overrides`.
    """

    def __init__(self, core: _core.Scenario, origin: tuple[Any, ...]) -> None:
        self._core = core
        self._origin = origin  # ("file", path, overrides) or ("text", text, source, overrides)

    @classmethod
    def load(cls, path: PathLike, overrides: Overrides = None) -> "Scenario":
        """Loads a scenario file; ``overrides`` maps dotted keys to values (or is a list of
        ``"key=value"``) and is validated exactly like ``--set``."""
        path = os.fspath(path)
        ov = _override_list(overrides)
        return cls(_core.load_scenario(path, ov), ("file", path, ov))

    @classmethod
    def from_toml(cls, text: str, source: str = "<string>",
                  overrides: Overrides = None) -> "Scenario":
        """A scenario from TOML text; ``source`` names it in errors and locates relative paths
        (learning.models_dir) as if it were a file."""
        ov = _override_list(overrides)
        return cls(_core.parse_scenario(text, source, ov), ("text", text, source, ov))

    @classmethod
    def from_dict(cls, tables: Mapping[str, Any], source: str = "<dict>",
                  overrides: Overrides = None) -> "Scenario":
        """A scenario from nested dicts with the file's tables and keys
        (``{"chief": {...}, "deputy": {...}, ...}``)."""
        return cls.from_toml(_to_toml(tables), source, overrides)

    def with_overrides(self, overrides: Overrides) -> "Scenario":
        """A new scenario: this one with more overrides applied (later ones win)."""
        ov = _override_list(overrides)
        if self._origin[0] == "file":
            return Scenario.load(self._origin[1], self._origin[2] + ov)
        return Scenario.from_toml(self._origin[1], self._origin[2], self._origin[3] + ov)

    name = property(lambda self: self._core.name)
    source = property(lambda self: self._core.source, doc="file (or source name) it came from")
    description = property(lambda self: self._core.description)
    hash = property(lambda self: self._core.hash, doc="SHA-256 of the resolved scenario")
    resolved_toml = property(lambda self: self._core.resolved_toml,
                             doc="every key with its value, defaults included (canonical TOML)")
    dt_s = property(lambda self: self._core.dt_s, doc="control period, s")
    update_period_s = property(lambda self: self._core.update_period_s, doc="P_TSG, s")
    default_models_dir = property(lambda self: self._core.default_models_dir)

    def deputy_start(self, seed: int = 1, run_index: Optional[int] = None) -> Array:
        """The Deputy's ECI state at t = 0 that simulate flies: the nominal start, or dispersed
        draw run_index of seed (km, km/s)."""
        return self._core.deputy_start(
            integer("seed", seed), None if run_index is None else integer("run_index", run_index))

    def to_dict(self) -> dict[str, Any]:
        """Every key of the resolved scenario as nested dicts."""
        return tomllib.loads(self.resolved_toml)

    def __repr__(self) -> str:
        return f"<ltsg.Scenario {self.name!r} from {self.source!r}>"


# What every function taking a scenario accepts: a Scenario, a path or nested dicts.
ScenarioLike = Union[Scenario, str, "os.PathLike[str]", Mapping[str, Any]]


def load_scenario(path: PathLike, overrides: Overrides = None) -> Scenario:
    """Loads and validates a scenario file (see :meth:`Scenario.load`)."""
    return Scenario.load(path, overrides)


def as_scenario(scenario: ScenarioLike) -> Scenario:
    """A Scenario from a Scenario, a path or a dict."""
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, dict):
        return Scenario.from_dict(scenario)
    if isinstance(scenario, (str, os.PathLike)):
        return Scenario.load(scenario)
    raise TypeError(f"scenario: expected an ltsg.Scenario, a path or a dict, not "
                    f"{type(scenario).__name__}")
