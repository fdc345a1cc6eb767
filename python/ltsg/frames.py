# SPDX-License-Identifier: MIT
"""The Chief's rotating frames and orbital elements (docs/units_and_frames.md), the same
functions the scenario loader uses for ``deputy.dr_vnb_km`` and friends.

VNB: x along the Chief's velocity, y along the orbit normal r x v, z = x cross y.
LVLH (Hill, RSW): x radially outward, z along r x v, y = z cross x (along the track).
Relative velocity in either frame is the one seen in the rotating frame: the time derivative of
the relative position expressed in the frame (VNB turns at v x a / |v|^2, LVLH at r x v / |r|^2
under two-body gravity). States are numpy arrays of 6 values (km, km/s), or (n, 6).

    chief = ltsg.frames.elements_to_state(7078.0, 0.012, 1.72, 0.0, 0.0, 0.0)
    deputy = ltsg.frames.from_vnb(chief, [-20.0, 0.0, -1.0, 0.0, 0.0, 0.0])  # behind, below
"""

import numpy as np
import numpy.typing as npt

from . import _core

ArrayLike = npt.ArrayLike
Array = npt.NDArray[np.float64]

MU_EARTH_KM3_S2 = 398600.4418


def to_vnb(chief: ArrayLike, x: ArrayLike, mu_km3_s2: float = MU_EARTH_KM3_S2) -> Array:
    """x - chief in the Chief's rotating VNB frame: (6,) or (n, 6), km and km/s."""
    return _core.to_vnb(chief, x, mu_km3_s2)


def from_vnb(chief: ArrayLike, rel: ArrayLike, mu_km3_s2: float = MU_EARTH_KM3_S2) -> Array:
    """The ECI state whose rotating-VNB state relative to ``chief`` is ``rel``."""
    return _core.from_vnb(chief, rel, mu_km3_s2)


def to_lvlh(chief: ArrayLike, x: ArrayLike) -> Array:
    """x - chief in the Chief's rotating LVLH frame: (6,) or (n, 6), km and km/s."""
    return _core.to_lvlh(chief, x)


def from_lvlh(chief: ArrayLike, rel: ArrayLike) -> Array:
    """The ECI state whose rotating-LVLH state relative to ``chief`` is ``rel``."""
    return _core.from_lvlh(chief, rel)


def elements_to_state(a_km: float, e: float, i_rad: float, raan_rad: float, argp_rad: float,
                      nu_rad: float, mu_km3_s2: float = MU_EARTH_KM3_S2) -> Array:
    """ECI state (6,) of classical elements (rad)."""
    return _core.elements_to_state(a_km, e, i_rad, raan_rad, argp_rad, nu_rad, mu_km3_s2)


def state_to_elements(x: ArrayLike, mu_km3_s2: float = MU_EARTH_KM3_S2) -> dict[str, float]:
    """Classical elements of an elliptic ECI state: a dict a_km, e, i_rad, raan_rad, argp_rad,
    nu_rad (angles in [0, 2 pi))."""
    return _core.state_to_elements(x, mu_km3_s2)


def calendar_after(epoch: str, elapsed_s: float, decimals: int = 6) -> str:
    """The calendar time ``elapsed_s`` SI seconds after ``epoch`` ("YYYY-MM-DDThh:mm:ss UTC" or
    "... TDB"), in the epoch's scale; UTC counts leap seconds (23:59:60)."""
    return _core.calendar_after(epoch, float(elapsed_s), int(decimals))


__all__ = ["MU_EARTH_KM3_S2", "calendar_after", "elements_to_state", "from_lvlh", "from_vnb",
           "state_to_elements", "to_lvlh", "to_vnb"]
