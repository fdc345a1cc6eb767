# SPDX-License-Identifier: MIT
# Readers of what the CLI writes: summaries, trajectories, datasets.
import os

import numpy as np
import pytest

import ltsg
from conftest import LEO, run_cli


def test_a_dataset_reads_as_numpy_with_its_offsets(cli, tmp_path):
    path = tmp_path / "d.h5"
    run_cli(cli, "dataset", LEO, "--trajectories", "3", "--seed", "2", "--out", str(path),
            "--quiet", "--set", "mission.duration_periods=1.0")
    d = ltsg.read_dataset(path)
    assert d["scenario_name"] == "leo" and d["seed"] == 2
    n = len(d["trajectory_index"])
    assert n == 3 and d["offset"].shape == (n + 1,)
    assert d["offset"][-1] == d["time_s"].shape[0] == d["chief_eci"].shape[0]
    assert d["deputy_eci"].shape[1] == 6
    assert d["relabel"] is None and d["t_back_prev_s"] is None
    first = slice(d["offset"][0], d["offset"][1])
    assert np.all(np.diff(d["time_s"][first]) > 0)


def test_a_relabelled_dataset_has_its_provenance_and_shifts_in_force(cli, tmp_path):
    path = tmp_path / "r.h5"
    run_cli(cli, "dataset", LEO, "--trajectories", "2", "--seed", "2", "--out", str(path),
            "--quiet", "--relabel-with", os.path.join(os.path.dirname(LEO), "..", "models", "leo"),
            "--round", "3")
    d = ltsg.read_dataset(path)
    assert d["schema_version"] == 2
    assert d["relabel"]["model_name"] == "leo" and d["relabel"]["round"] == 3
    prev, first = d["t_back_prev_s"], d["offset"][:-1]
    assert prev.shape == d["t_back_s"].shape
    assert np.allclose(prev[first], -d["period_s"])
    assert np.all(prev <= 0) and np.all(d["t_back_s"] <= 0)


def test_a_file_that_is_not_a_dataset_is_a_dataset_error(tmp_path):
    bad = tmp_path / "bad.h5"
    bad.write_bytes(b"not hdf5")
    with pytest.raises(ltsg.DatasetError) as e:
        ltsg.read_dataset(bad)
    assert e.value.exit_code == 4 and str(bad) in e.value.file


def test_missing_outputs_name_the_file(tmp_path):
    with pytest.raises(ltsg.InputError) as e:
        ltsg.read_summary(tmp_path)
    assert "summary.json" in e.value.file
    with pytest.raises(ltsg.InputError):
        ltsg.read_trajectory(tmp_path / "none.csv")
    with pytest.raises(ltsg.InputError):
        ltsg.read_campaign(tmp_path)


def test_a_simulate_directory_reads_back(cli, tmp_path):
    run_cli(cli, "simulate", LEO, "--governor", "none", "--out", str(tmp_path / "m"), "--quiet")
    s = ltsg.read_summary(tmp_path / "m")
    t = ltsg.read_trajectory(tmp_path / "m" / "trajectory.csv")
    assert s["governor"] == "none"
    assert t["t_s"].shape[0] == t["u_km_s2"].shape[0] > 1000


@pytest.mark.parametrize("array", ["deputy_eci", "rel_position_vnb_km"])
def test_a_tampered_results_trajectory_is_refused_as_inspect_refuses_it(cli, tmp_path, array):
    h5py = pytest.importorskip("h5py")
    out = tmp_path / "m"
    run_cli(cli, "simulate", LEO, "--governor", "none", "--out", str(out), "--quiet",
            "--set", "mission.duration_periods=0.2")
    path = out / "results.h5"
    assert ltsg.read_results_trajectory(path, "none", 0)["t_s"].shape[0] > 0
    with h5py.File(path, "r+") as f:
        f["trajectories"][array][5, 0] += 1.0  # one km
    with pytest.raises(ltsg.DatasetError, match="changed or damaged"):
        ltsg.read_results_trajectory(path, "none", 0)


def test_to_xarray_has_the_run_governor_and_time_dimensions(leo, tmp_path):
    xr = pytest.importorskip("xarray")
    c = ltsg.campaign(leo.with_overrides({"mission.duration_periods": 0.3}), runs=2,
                      governor="tsg,none", seed=2, jobs=2, retain="full", out=tmp_path / "c")
    ds = c.to_xarray()
    assert isinstance(ds, xr.Dataset)
    assert ds["delta_v_km_s"].dims == ("run", "governor")
    assert list(ds["governor"].values) == ["tsg", "none"]
    assert ds["deputy_eci"].dims == ("run", "governor", "time", "axis6")
    assert ds["h1"].attrs["units"] == "1"
    t = c.trajectory(1, "none")
    np.testing.assert_array_equal(ds["deputy_eci"].sel(run=1, governor="none").values[:len(t["t_s"])],
                                  t["deputy_eci"])
    np.testing.assert_array_equal(ds["time"].values[:len(t["t_s"])], t["t_s"])
    assert float(ds["delta_v_km_s"].sel(run=0, governor="tsg")) == c.table("tsg")["delta_v_km_s"][0]
    m = ltsg.simulate(leo, governor="none")
    mx = m.to_xarray()
    assert mx["rel_position_vnb_km"].dims == ("time", "axis3") and len(mx["time"]) == len(m.trajectory["t_s"])
    # Without trajectories: the records only, and trajectory() says how to keep them.
    s = ltsg.campaign(leo, runs=1, governor="none", seed=2, out=tmp_path / "s")
    assert "time" not in s.to_xarray().dims
    with pytest.raises(ltsg.InputError, match="retain='full'"):
        s.trajectory(0, "none")
