# SPDX-License-Identifier: MIT
"""The scenarios and models shipped with ltsg, wherever it is installed:
``ltsg.data.scenario("leo")`` is the path of leo.toml, ``ltsg.data.models("leo")`` its model
directory. Looked up in $LTSG_DATA_DIR, then share/ltsg of the installed tree (beside this
package's prefix), then the source tree the module was built from."""

import os
from typing import Iterator

from . import _core
from .errors import InputError


def _roots() -> Iterator[str]:
    env = os.environ.get("LTSG_DATA_DIR")
    if env:
        yield env
    here = os.path.dirname(os.path.abspath(__file__))
    # <prefix>/lib/python3/dist-packages/ltsg -> <prefix>/share/ltsg
    prefix = here
    for _ in range(6):
        prefix = os.path.dirname(prefix)
        yield os.path.join(prefix, "share", "ltsg")
    if _core.source_dir:
        yield _core.source_dir


def data_dir() -> str:
    """The directory holding scenarios/ and models/."""
    for root in _roots():
        if os.path.isdir(os.path.join(root, "scenarios")):
            return root
    raise InputError("ltsg.data: no scenarios/ found (set LTSG_DATA_DIR)", "", "LTSG_DATA_DIR",
                     "no scenarios/ found")


def scenarios() -> list[str]:
    """Names of the shipped scenarios."""
    d = os.path.join(data_dir(), "scenarios")
    return sorted(f[:-5] for f in os.listdir(d) if f.endswith(".toml"))


def scenario(name: str) -> str:
    """Path of the shipped scenario ``name`` ("leo", "molniya", ...)."""
    path = os.path.join(data_dir(), "scenarios", name + ".toml")
    if not os.path.isfile(path):
        raise InputError(f"ltsg.data: no scenario {name!r} (shipped: {', '.join(scenarios())})",
                         path, "", "no such scenario")
    return path


def models(name: str) -> str:
    """Directory of the shipped models of scenario ``name``."""
    path = os.path.join(data_dir(), "models", name)
    if not os.path.isdir(path):
        raise InputError(f"ltsg.data: no models for {name!r}", path, "", "no such model")
    return path


__all__ = ["data_dir", "models", "scenario", "scenarios"]
