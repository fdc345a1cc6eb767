# SPDX-License-Identifier: MIT
"""ltsg: constraint-enforcing rendezvous and docking guidance with a (learning-based) Time
Shift Governor, from Python (docs/python.md).

    import ltsg
    sc = ltsg.load_scenario("scenarios/leo.toml", {"governor.tolerance_s": 1e-5})
    m = ltsg.simulate(sc, governor="tsg")
    m.summary["delta_v_km_s"], m.trajectory["t_back_s"]
    c = ltsg.campaign(sc, runs=20, governors="tsg,ltsg", out="out/sweep")
    ltsg.report("out/sweep")
    ltsg.data.scenario("leo"), ltsg.frames.from_vnb(chief, rel), ltsg.read_oem("ephemeris.oem")
"""

from . import _core, data, frames
from .campaign import Progress, campaign, print_progress
from .errors import DatasetError, Error, InputError, IoError, ModelError
from .governor import Governor
from .mission import Mission, simulate
from .oem import Oem, OemSegment, read_oem
from .readers import (Campaign, read_campaign, read_dataset, read_results_trajectory,
                      read_runs_csv, read_summary, read_trajectory)
from .report import report
from .scenario import Scenario, load_scenario

__version__ = _core.version
git_commit = _core.git_commit

__all__ = [
    "Campaign", "DatasetError", "Error", "Governor", "InputError", "IoError", "Mission",
    "ModelError", "Oem", "OemSegment", "Progress", "Scenario", "campaign", "data", "frames",
    "load_scenario", "print_progress", "read_campaign", "read_dataset", "read_oem",
    "read_results_trajectory", "read_runs_csv", "read_summary", "read_trajectory", "report",
    "simulate",
]
