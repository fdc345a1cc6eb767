# SPDX-License-Identifier: MIT
"""Readers of what the CLI writes (README "Outputs"): mission summaries and trajectories,
campaign directories, datasets."""

import csv
import json
import os
import tomllib

from typing import Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from . import _core
from .errors import InputError, integer

PathLike = Union[str, "os.PathLike[str]"]
Array = npt.NDArray[np.float64]

def _file_in(path: PathLike, name: str) -> str:
    path = os.fspath(path)
    return os.path.join(path, name) if os.path.isdir(path) else path


def _read_json(path: str, what: str) -> Any:
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except FileNotFoundError:
        raise InputError(f"{path}: no {what} here", path, "", f"no {what} here") from None
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: not JSON ({e})", path, "", f"not JSON ({e})") from None


def read_summary(path: PathLike) -> dict[str, Any]:
    """summary.json of a mission (a file, or the directory ``ltsg simulate`` wrote) as a dict."""
    return _read_json(_file_in(path, "summary.json"), "summary.json")


def read_trajectory(path: PathLike) -> dict[str, Array]:
    """trajectory.csv (a file or a mission directory) as numpy arrays, with the keys of
    :attr:`ltsg.Mission.trajectory`."""
    path = _file_in(path, "trajectory.csv")
    try:
        with open(path, encoding="utf-8") as f:
            header = f.readline().strip().split(",")
            data = np.loadtxt(f, delimiter=",", ndmin=2)
    except FileNotFoundError:
        raise InputError(f"{path}: no trajectory.csv here", path, "", "no trajectory.csv here") \
            from None
    except ValueError as e:
        raise InputError(f"{path}: not a trajectory CSV ({e})", path, "", str(e)) from None
    col = {name: i for i, name in enumerate(header)}
    expected = _core.csv_column_names()  # the one table of column names (docs/results.md)
    missing = [c for c in expected if c not in col]
    if missing:
        raise InputError(f"{path}: header: missing columns {missing}", path, "header",
                         f"missing columns {missing}")
    if data.size == 0:
        data = np.zeros((0, len(header)))
    out = {}
    for name, width, first, *_ in _core.trajectory_columns():
        if first < 0:
            continue  # derived: with_relative_states
        idx = [col[c] for c in expected[first:first + width]]
        out[name] = np.ascontiguousarray(data[:, idx[0]] if width == 1 else data[:, idx])
    out["virtual_target_eci"] = out["target_eci"]  # the name of ltsg 0.1 (one array, two keys)
    return with_relative_states(out, _mu_beside(path))


def _mu_beside(path: str) -> float:
    """mu of the config.resolved.toml beside a trajectory.csv, else the Earth's."""
    from .frames import MU_EARTH_KM3_S2
    config = os.path.join(os.path.dirname(os.path.abspath(path)), "config.resolved.toml")
    try:
        with open(config, "rb") as f:
            return float(tomllib.load(f)["chief"]["mu_km3_s2"])
    except (OSError, KeyError, ValueError, tomllib.TOMLDecodeError):
        return MU_EARTH_KM3_S2


def with_relative_states(t: dict[str, Array], mu_km3_s2: float) -> dict[str, Array]:
    """Adds the Deputy relative to the Chief in the rotating VNB and LVLH frames (n, 3), as
    :attr:`ltsg.Mission.trajectory` has them."""
    from . import frames
    n = len(t["t_s"])
    vnb = frames.to_vnb(t["chief_eci"], t["deputy_eci"], mu_km3_s2) if n else np.zeros((0, 6))
    lvlh = frames.to_lvlh(t["chief_eci"], t["deputy_eci"]) if n else np.zeros((0, 6))
    t["rel_position_vnb_km"], t["rel_velocity_vnb_km_s"] = vnb[:, :3].copy(), vnb[:, 3:].copy()
    t["rel_position_lvlh_km"], t["rel_velocity_lvlh_km_s"] = lvlh[:, :3].copy(), lvlh[:, 3:].copy()
    return t


def trajectory_frame(trajectory: dict[str, Array]) -> Any:
    """A trajectory dict as a pandas DataFrame with the CSV's column names (needs pandas)."""
    import pandas as pd  # optional dependency
    names = _core.csv_column_names()
    columns = {}
    for name, width, first, *_ in _core.trajectory_columns():
        if first < 0:
            continue
        values = trajectory[name]
        for j in range(width):
            columns[names[first + j]] = values if width == 1 else values[:, j]
    return pd.DataFrame(columns)


class Campaign:
    """A campaign directory (``ltsg campaign`` or :func:`ltsg.campaign`): its summary
    (summary.json), manifest, one record per (run, governor), and per-run trajectories when it
    was run with retain="full"."""

    def __init__(self, out_dir: PathLike) -> None:
        self.out_dir = os.fspath(out_dir)
        path = os.path.join(self.out_dir, "summary.json")
        if not os.path.exists(path):
            raise InputError(f"{path}: no campaign summary.json (is the campaign complete?) here",
                             path, "", "no campaign summary.json (is the campaign complete?) here")
        # Read and checked by the C++ reader (io::ReadCampaignSummary): the keys of summary.json.
        self.summary = json.loads(_core.read_campaign_summary(path))
        self.manifest = _read_json(os.path.join(self.out_dir, "manifest.json"), "manifest.json")
        self._records: Optional[list[dict[str, Any]]] = None

    governors = property(lambda self: list(self.summary["governors"]))
    runs = property(lambda self: self.summary["runs"])
    results_sha256 = property(lambda self: self.summary["results_sha256"],
                              doc="hash of every record, timings excluded (bit-reproducibility)")

    def records(self, governor: Optional[str] = None) -> list[dict[str, Any]]:
        """The run records (dicts, as runs/<governor>/<run>.json), ordered by run index."""
        if self._records is None:
            texts = _core.read_run_records(self.out_dir, self.governors)
            order = {g: i for i, g in enumerate(self.governors)}
            self._records = sorted((json.loads(t) for t in texts),
                                   key=lambda r: (r["run_index"], order[r["governor"]]))
        records = self._records
        if governor is None:
            return list(records)
        return [r for r in records if r["governor"] == governor]

    def table(self, governor: str) -> dict[str, Array]:
        """One governor's runs as numpy columns (numbers and booleans; None reads as NaN)."""
        recs = self.records(governor)
        if not recs:
            raise InputError(f"{self.out_dir}: no runs of governor {governor!r}", self.out_dir,
                             "governor", f"no runs of governor {governor!r}")
        out = {}
        for key, value in recs[0].items():
            if isinstance(value, (bool, int, float)) or value is None:
                vals = [r.get(key) for r in recs]
                out[key] = np.array([np.nan if v is None else v for v in vals],
                                    dtype=bool if isinstance(value, bool) else float)
        return out

    def trajectory(self, run_index: int, governor: str) -> dict[str, Array]:
        """The retained trajectory of one run (retain="full"): from results.h5, or from the
        run's CSV (format="csv", or a campaign of an ltsg before results.h5)."""
        retain = self.manifest.get("retain", "full")
        if retain != "full":
            raise InputError(f"{self.out_dir}: the campaign kept no trajectory (retain={retain!r}): "
                             "fly it with ltsg.campaign(..., retain='full')", self.out_dir,
                             "retain", f"retain={retain!r}: no trajectory kept")
        path = os.path.join(self.out_dir, "runs", governor,
                            f"run_{integer('run_index', run_index):06d}.trajectory.csv")
        if os.path.exists(path):
            return read_trajectory(path)
        return read_results_trajectory(os.path.join(self.out_dir, "results.h5"), governor,
                                       run_index)

    def to_pandas(self) -> Any:
        """Every record as a pandas DataFrame (needs pandas)."""
        import pandas as pd
        return pd.DataFrame(self.records())

    def to_xarray(self, trajectories: bool = True, runs: Optional[Sequence[int]] = None) -> Any:
        """The campaign as an xarray Dataset (needs xarray): every numeric record field on
        dimensions (run, governor), and with ``trajectories`` (when the campaign kept them) each
        trajectory array on (run, governor, time[, axis]), NaN past a run's last sample. The time
        coordinate is t_s (s); ``runs`` (a list of run indices) bounds the memory: a 100-run LEO
        campaign of two governors holds about 460 MB of trajectories."""
        import xarray as xr
        govs = self.governors
        run_ids = sorted({r["run_index"] for r in self.records()}) if runs is None else \
            [integer("runs[]", k) for k in runs]
        data: dict[str, tuple[Any, ...]] = {}
        for key in self.table(govs[0]):
            grid = np.full((len(run_ids), len(govs)), np.nan)
            for j, g in enumerate(govs):
                col = self.table(g)
                index = {int(k): i for i, k in enumerate(col["run_index"])}
                for i, k in enumerate(run_ids):
                    if k in index:
                        grid[i, j] = col[key][index[k]]
            data[key] = (("run", "governor"), grid)
        coords = {"run": run_ids, "governor": govs}
        if trajectories and self.manifest.get("retain", "full") == "full":
            loaded = {(k, g): self.trajectory(k, g) for k in run_ids for g in govs}
            longest = max(loaded.values(), key=lambda t: len(t["t_s"]))
            n = len(longest["t_s"])
            coords["time"] = longest["t_s"]  # every run samples the same control steps
            for name, width, first, units, *_ in _core.trajectory_columns():
                if name == "t_s":
                    continue
                shape = (len(run_ids), len(govs), n) + (() if width == 1 else (width,))
                grid = np.full(shape, np.nan)
                for i, k in enumerate(run_ids):
                    for j, g in enumerate(govs):
                        a = loaded[(k, g)][name]
                        grid[i, j, :len(a)] = a
                dims = ("run", "governor", "time") + (() if width == 1 else (f"axis{width}",))
                data[name] = (dims, grid, {"units": units})
            for name in ("rel_position_lvlh_km", "rel_velocity_lvlh_km_s"):
                grid = np.full((len(run_ids), len(govs), n, 3), np.nan)
                for i, k in enumerate(run_ids):
                    for j, g in enumerate(govs):
                        a = loaded[(k, g)][name]
                        grid[i, j, :len(a)] = a
                data[name] = (("run", "governor", "time", "axis3"), grid,
                              {"units": "km" if name.endswith("_km") else "km/s"})
        ds = xr.Dataset(data, coords=coords)
        ds.attrs.update({"scenario": self.summary.get("scenario", ""),
                         "results_sha256": self.results_sha256,
                         "seed": self.summary.get("seed", 0)})
        return ds

    def __repr__(self) -> str:
        parts = ", ".join(f"{g} {v['success_rate'] * 100:.0f} % success"
                          for g, v in self.summary["governors"].items())
        return f"<ltsg.Campaign {self.out_dir}: {self.runs} runs, {parts}>"


def read_results_trajectory(path: PathLike, governor: str,
                            run_index: int = 0) -> dict[str, Array]:
    """One run's trajectory from a results.h5 (docs/results.md), validated, with the keys of
    :attr:`ltsg.Mission.trajectory`. h5py reads the file too; this needs nothing but ltsg."""
    return _core.read_results_trajectory(os.fspath(path), governor,
                                         integer("run_index", run_index))


def read_campaign(path: PathLike) -> Campaign:
    """A finished campaign directory as a :class:`Campaign`."""
    return Campaign(path)


def read_dataset(path: PathLike) -> dict[str, Array]:
    """An HDF5 training dataset (docs/dataset.md), validated like ``ltsg inspect``, as a dict of
    numpy arrays: per trajectory (trajectory_index, split, success, initial_deputy_eci),
    ``offset`` (samples of trajectory t are offset[t]:offset[t+1]) and per sample (time_s,
    t_back_s, distance_km, phase_s, chief_eci, deputy_eci)."""
    return _core.read_dataset(os.fspath(path))


def read_runs_csv(path: PathLike) -> list[dict[str, str]]:
    """runs.csv of a campaign as a list of dicts of strings."""
    with open(_file_in(path, "runs.csv"), encoding="utf-8", newline="") as f:
        return list(csv.DictReader(f))
