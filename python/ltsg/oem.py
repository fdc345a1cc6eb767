# SPDX-License-Identifier: MIT
"""CCSDS Orbit Ephemeris Messages in KVN (CCSDS 502.0-B-3), read without the C++ writer:
``ltsg.read_oem(path)`` parses any OEM with one or more segments (docs/results.md, "CCSDS OEM").
"""

import os

from typing import Any, NoReturn, Optional, Union

import numpy as np
import numpy.typing as npt

from .errors import InputError


class OemSegment:
    """One segment: ``meta`` (the metadata keywords as strings), ``epochs`` (the time tags as
    written, in meta["TIME_SYSTEM"]), ``states`` (n, 6) km and km/s, ``comments``."""

    def __init__(self, meta: dict[str, str], epochs: list[str], states: npt.NDArray[np.float64],
                 comments: list[str]) -> None:
        self.meta, self.epochs, self.states, self.comments = meta, epochs, states, comments

    name = property(lambda self: self.meta.get("OBJECT_NAME", ""))

    def __repr__(self) -> str:
        return (f"<OemSegment {self.name}: {len(self.epochs)} states, "
                f"{self.meta.get('START_TIME')} .. {self.meta.get('STOP_TIME')} "
                f"{self.meta.get('TIME_SYSTEM')}>")


class Oem:
    """An OEM: ``header`` (CCSDS_OEM_VERS, CREATION_DATE, ORIGINATOR, ...) and ``segments``;
    ``oem["DEPUTY"]`` is the segment of that object."""

    def __init__(self, header: dict[str, Any], segments: list[OemSegment]) -> None:
        self.header, self.segments = header, segments

    def __getitem__(self, name: str) -> OemSegment:
        for s in self.segments:
            if s.name == name:
                return s
        raise KeyError(f"no segment of object {name!r}: {[s.name for s in self.segments]}")


_REQUIRED_META = ("OBJECT_NAME", "OBJECT_ID", "CENTER_NAME", "REF_FRAME", "TIME_SYSTEM",
                  "START_TIME", "STOP_TIME")


def read_oem(path_given: Union[str, "os.PathLike[str]"]) -> Oem:
    """Parses an OEM file (KVN). Raises ltsg.InputError naming the file, the line and the reason
    for anything that is not an OEM."""
    path = os.fspath(path_given)

    def bad(line_no: int, why: str) -> NoReturn:
        where = f"line {line_no}" if line_no else ""
        raise InputError(f"{path}: {where}: {why}", path, where, why)

    try:
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
    except FileNotFoundError:
        raise InputError(f"{path}: no such file", path, "", "no such file") from None
    header: dict[str, Any] = {}
    segments: list[OemSegment] = []
    meta: Optional[dict[str, str]] = None
    rows: list[list[float]] = []
    epochs: list[str] = []
    comments: list[str] = []
    state = "header"
    for n, raw in enumerate(lines, 1):
        line = raw.strip()
        if not line:
            continue
        if line.startswith("COMMENT"):
            (comments if state != "header" else header.setdefault("COMMENT", [])).append(
                line[7:].strip())
            continue
        if line == "META_START":
            if meta is not None:
                segments.append(OemSegment(meta, epochs, np.array(rows).reshape(-1, 6), comments))
            meta, rows, epochs, comments, state = {}, [], [], [], "meta"
            continue
        if line == "META_STOP":
            if state != "meta":
                bad(n, "META_STOP outside a metadata block")
            assert meta is not None  # state "meta" follows META_START
            missing = [k for k in _REQUIRED_META if k not in meta]
            if missing:
                bad(n, f"metadata lacks {missing}")
            state = "data"
            continue
        if state in ("header", "meta"):
            if "=" not in line:
                bad(n, f"expected KEYWORD = value, got {line!r}")
            key, value = (s.strip() for s in line.split("=", 1))
            target = header if state == "header" or meta is None else meta
            target[key] = value
            continue
        fields = line.split()
        if len(fields) not in (7, 10):
            bad(n, f"a state line has an epoch and 6 (or 9) values, got {len(fields)} fields")
        try:
            values = [float(v) for v in fields[1:7]]
        except ValueError:
            bad(n, f"not a number in {line!r}")
        epochs.append(fields[0])
        rows.append(values)
    if meta is not None:
        segments.append(OemSegment(meta, epochs, np.array(rows).reshape(-1, 6), comments))
    if "CCSDS_OEM_VERS" not in header:
        bad(1, "no CCSDS_OEM_VERS: not an OEM")
    return Oem(header, segments)
