# SPDX-License-Identifier: MIT
"""The governor in a user's own loop (docs/python.md, "Your own plant")."""

import os

from typing import Any, Optional

import numpy as np
import numpy.typing as npt

from . import _core
from .scenario import Array, PathLike, ScenarioLike, as_scenario


class Governor:
    """A time-shift governor over a scenario's closed-loop model, stepped by the caller.

    kind: "tsg" (bisection), "ltsg" (learned, hybrid; models: its model directory, default the
    scenario's) or "none" (t_back = 0). Steps are control steps k (t = k * dt_s from the Chief's
    epoch); states are Deputy ECI states [x, y, z km, vx, vy, vz km/s].

    The loop (the flight-code contract of ShiftGovernor, include/ltsg/governor/shift_governor.hpp)::

        g.initialize(0, x)
        for k in range(steps):
            if k % every == 0 and not g.finished:
                s = g.update(k, x)   # s["unverified"]: no verified shift, say so
            u = g.control(k, x)      # saturated LQR toward the virtual target
            x = your_plant(x, u)
    """

    def __init__(self, scenario: ScenarioLike, kind: str = "tsg",
                 models: Optional[PathLike] = None) -> None:
        self.scenario = as_scenario(scenario)
        self._core = _core.Governor(self.scenario._core, kind, os.fspath(models) if models else "")

    kind = property(lambda self: self._core.kind)
    t_back_s = property(lambda self: self._core.t_back_s, doc="the shift in force, s")
    finished = property(lambda self: self._core.finished,
                        doc="t_back = 0 verified for every later step: no more updates needed")
    dt_s = property(lambda self: self._core.dt_s, doc="control period, s")
    period_s = property(lambda self: self._core.period_s, doc="Chief orbit period, s")
    mu_km3_s2 = property(lambda self: self._core.mu_km3_s2, doc="the model's gravity parameter")

    @property
    def update_every_steps(self) -> int:
        """Control steps between governor updates (P_TSG / dt)."""
        return int(round(self.scenario.update_period_s / self.dt_s))

    def initialize(self, k: int, state: npt.ArrayLike) -> dict[str, Any]:
        """The initial shift at step k: a dict (feasible, t_back_s, message, ...)."""
        return self._core.initialize(int(k), np.asarray(state, dtype=float))

    def update(self, k: int, state: npt.ArrayLike) -> dict[str, Any]:
        """One governor update at step k: a dict (t_back_s, termination, unverified, ...)."""
        return self._core.update(int(k), np.asarray(state, dtype=float))

    def control(self, k: int, state: npt.ArrayLike) -> Array:
        """The saturated DTLQ control at step k for the shift in force, km/s^2 (3,)."""
        return self._core.control(int(k), np.asarray(state, dtype=float))

    def chief(self, k: int) -> Array:
        """The Chief's ECI state at step k (the model's Keplerian orbit)."""
        return self._core.chief(int(k))

    def virtual_target(self, k: int) -> Array:
        """X_c(t_k + t_back) for the shift in force."""
        return self._core.virtual_target(int(k))

    def propagate(self, state: npt.ArrayLike, u: npt.ArrayLike) -> Array:
        """The model's own plant: one control period of two-body motion under u (RK4)."""
        return self._core.propagate(np.asarray(state, dtype=float), np.asarray(u, dtype=float))

    def constraints(self, k: int, state: npt.ArrayLike,
                    u: npt.ArrayLike) -> tuple[float, float, float]:
        """(h1, h2 km/s^2, h3 km/s) at step k; each <= 0 when satisfied (SPEC §3)."""
        return self._core.constraints(int(k), np.asarray(state, dtype=float),
                                      np.asarray(u, dtype=float))

    def __repr__(self) -> str:
        return f"<ltsg.Governor {self.kind} on {self.scenario.name!r}, t_back {self.t_back_s} s>"
