# SPDX-License-Identifier: MIT
"""One mission from a scenario: ``ltsg.simulate`` (the library's ``ltsg simulate``)."""

import json
import os
import time
from typing import Any, Literal, Optional, Sequence, Union, overload

from . import _core
from .errors import integer
from .scenario import Array, PathLike, Scenario, ScenarioLike, as_scenario

_GOVERNORS = ("tsg", "ltsg", "none", "mpc")


class Mission:
    """A flown mission: ``summary`` (the dict ``summary.json`` holds), ``trajectory`` (numpy
    arrays, one row per control step, ECI, km, km/s, km/s^2, s) and ``updates`` (one entry per
    active governor update)."""

    def __init__(self, core: _core.Mission, scenario: Scenario,
                 overhead: Optional[dict[str, float]]) -> None:
        self._core = core
        self.scenario = scenario
        self._summary: Optional[dict[str, Any]] = None
        self._trajectory: Optional[dict[str, Array]] = None
        self._updates: Optional[dict[str, Any]] = None
        self.timing = overhead  # {"core_s": ..., "total_s": ...}: see docs/python.md

    governor = property(lambda self: self._core.governor)
    status = property(lambda self: self._core.status,
                      doc="success, infeasible_start, not_docked, violation, non_finite or "
                          "hard_contact")
    success = property(lambda self: self._core.success)

    @property
    def summary(self) -> dict[str, Any]:
        """summary.json as a dict: the same keys and values as ``ltsg simulate`` writes."""
        if self._summary is None:
            self._summary = json.loads(self._core.summary_json())
        return self._summary

    @property
    def trajectory(self) -> dict[str, Array]:
        """Time histories (numpy), named as results.h5 names them: t_s (n,), chief_eci,
        deputy_eci, target_eci (the virtual target; also under its old key virtual_target_eci)
        (n, 6),
        u_km_s2 (n, 3), t_back_s, h1, h2_km_s2, h3_km_s (n,), and the Deputy relative to the
        Chief in its rotating frames (n, 3): rel_position_vnb_km, rel_velocity_vnb_km_s,
        rel_position_lvlh_km, rel_velocity_lvlh_km_s (velocities as seen in the rotating
        frame, ltsg.frames). Empty with record_trajectory=False."""
        if self._trajectory is None:
            self._trajectory = self._core.trajectory()
        return self._trajectory

    @property
    def updates(self) -> dict[str, Any]:
        """Active governor updates (numpy columns and lists of names): t_s (mission time of the
        update, s), step, t_back_s, predictions, steps, wall_time_s (the update's wall-clock
        time, s; also under its old key time_s), bisection, unverified, termination, learned."""
        if self._updates is None:
            self._updates = self._core.updates()
        return self._updates

    def relative_state(self) -> Array:
        """Deputy minus Chief, ECI (n, 6): km and km/s."""
        t = self.trajectory
        return t["deputy_eci"] - t["chief_eci"]

    def oem_text(self) -> str:
        """The CCSDS OEM (KVN) of the Chief, the Deputy and the virtual target: time tags from
        the scenario's ``scenario.epoch`` (raises ltsg.InputError naming it when unset)."""
        return self._core.oem_text()

    def write_oem(self, path: PathLike) -> str:
        """Writes :meth:`oem_text` to ``path`` atomically (temporary file, then rename); returns
        the path. Read it back with ``ltsg.read_oem``."""
        path = os.fspath(path)
        text = self.oem_text()
        tmp = f"{path}.tmp.{os.getpid()}"
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
        return path

    def to_xarray(self) -> Any:
        """The trajectory as an xarray Dataset on dimension time (coordinate t_s, s), each array
        with its units (needs xarray)."""
        import xarray as xr
        t = self.trajectory
        units = {name: u for name, _, _, u, *_ in _core.trajectory_columns()}
        data = {}
        for name, values in t.items():
            if name in ("t_s", "virtual_target_eci"):
                continue
            dims = ("time",) if values.ndim == 1 else ("time", f"axis{values.shape[1]}")
            data[name] = (dims, values, {"units": units.get(name, "km" if name.endswith("_km")
                                                               else "km/s")})
        ds = xr.Dataset(data, coords={"time": t["t_s"]})
        ds.attrs.update({"governor": self.governor, "status": self.status,
                         "scenario": self.scenario.name})
        return ds

    def to_pandas(self) -> Any:
        """The trajectory as a pandas DataFrame with the CSV's column names (needs pandas)."""
        from .readers import trajectory_frame
        return trajectory_frame(self.trajectory)

    def __repr__(self) -> str:
        s = self.summary
        return (f"<ltsg.Mission {self.governor}: {self.status}, delta-V "
                f"{s['delta_v_km_s']:.4f} km/s, {s['violations']} violations>")


def _governor_list(governor: Union[str, Sequence[str]]) -> list[str]:
    if isinstance(governor, str):
        return governor.split(",")
    return list(governor)


GovernorName = Literal["tsg", "ltsg", "none", "mpc"]


@overload
def simulate(scenario: ScenarioLike, governor: GovernorName = ..., models: Optional[PathLike] = ...,
             seed: int = ..., run_index: Optional[int] = ..., record_trajectory: bool = ...,
             out: Optional[PathLike] = ...) -> "Mission": ...


@overload
def simulate(scenario: ScenarioLike, governor: Union[list[str], tuple[str, ...]],
             models: Optional[PathLike] = ..., seed: int = ..., run_index: Optional[int] = ...,
             record_trajectory: bool = ...,
             out: Optional[PathLike] = ...) -> dict[str, "Mission"]: ...


@overload  # a str known at run time only: one name gives a Mission, "a,b" a dict
def simulate(scenario: ScenarioLike, governor: str, models: Optional[PathLike] = ...,
             seed: int = ..., run_index: Optional[int] = ..., record_trajectory: bool = ...,
             out: Optional[PathLike] = ...) -> Union["Mission", dict[str, "Mission"]]: ...


def simulate(scenario: ScenarioLike, governor: Union[str, Sequence[str]] = "tsg",
             models: Optional[PathLike] = None, seed: int = 1, run_index: Optional[int] = None,
             record_trajectory: bool = True,
             out: Optional[PathLike] = None) -> Union["Mission", dict[str, "Mission"]]:
    """Flies one mission and returns a :class:`Mission`.

    scenario: an :class:`ltsg.Scenario`, a path or a dict. governor: "tsg", "ltsg", "none",
    "mpc" (the fuel-optimal MPC peer, docs/peers.md), or several ("ltsg,tsg" or a list): each is flown from the same start and a dict
    {name: Mission} is returned. models: model directory of "ltsg" (default: the scenario's).
    seed, run_index: fly dispersed draw run_index of seed (None: the nominal start). The
    mission runs without the GIL. out: a directory to write what ``ltsg simulate --out`` writes
    (trajectory.csv, summary.json, results.h5, ephemeris.oem with an epoch; one subdirectory per
    governor when several fly), ready for ``ltsg.report(out)``; it belongs to this call while it
    runs and is replaced as a whole. Raises ltsg.InputError (infeasible start, bad name, an
    out= holding other files) and ltsg.ModelError.
    """
    t0 = time.perf_counter()
    sc = as_scenario(scenario)
    names = _governor_list(governor)
    if out is not None and not record_trajectory:
        raise ValueError("out= writes the trajectories: keep record_trajectory=True")
    missions, core_s = _core.simulate(sc._core, names, os.fspath(models) if models else "",
                                      integer("seed", seed),
                                      None if run_index is None else integer("run_index", run_index),
                                      bool(record_trajectory),
                                      os.fspath(out) if out is not None else "")
    flown = {m.governor: Mission(m, sc, None) for m in missions}
    total = time.perf_counter() - t0
    for mission in flown.values():
        mission.timing = {"core_s": core_s, "total_s": total}
    if isinstance(governor, str) and "," not in governor:
        return flown[governor]
    return flown
