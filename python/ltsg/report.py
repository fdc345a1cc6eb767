# SPDX-License-Identifier: MIT
"""``ltsg.report(dir)``: the report of a campaign or simulate output directory, the same files as
``ltsg report DIR`` (report.md, report.html, figures/*.png; README "Report")."""

import os
import sys
from typing import Optional, Union

from . import _core


def _scripts_dir() -> str:
    from .data import data_dir
    try:
        d = os.path.join(data_dir(), "scripts")
    except Exception:  # noqa: BLE001 - no data found: the library's own fallback
        return ""
    return d if os.path.isfile(os.path.join(d, "report_html.py")) else ""


def report(dir: Union[str, "os.PathLike[str]"], max_rows: int = 2000, max_runs: int = 100,
           python: Optional[str] = None) -> dict[str, Optional[str]]:
    """Writes the report into ``dir`` and returns {"markdown", "html", "figures"} (figures is
    None for a campaign kept without trajectories: tables and distributions only). The plots
    run in ``python`` (default: this interpreter; needs numpy, matplotlib and plotly). Raises
    ltsg.InputError for a directory that is neither a campaign nor a simulate output."""
    return _core.write_report(os.fspath(dir), int(max_rows), int(max_runs),
                              python or sys.executable, _scripts_dir())
