# SPDX-License-Identifier: MIT
# ltsg.simulate: the CLI's mission, from Python, without the GIL.
import os
import threading
import time

import numpy as np
import pytest

import ltsg
from conftest import LEO, read_json, run_cli, without_timings


def test_results_are_the_clis_for_the_same_scenario_and_seed(cli, leo, tmp_path):
    out = tmp_path / "cli"
    run_cli(cli, "simulate", LEO, "--governor", "ltsg,tsg", "--seed", "7", "--run-index", "3",
            "--out", str(out), "--quiet")
    flown = ltsg.simulate(leo, governor="ltsg,tsg", seed=7, run_index=3)
    assert list(flown) == ["ltsg", "tsg"]
    for g, m in flown.items():
        cli_summary = read_json(out / g / "summary.json")
        assert without_timings(m.summary) == without_timings(cli_summary)
        cli_traj = ltsg.read_trajectory(out / g)
        for key, values in m.trajectory.items():
            # trajectory.csv holds shortest round-trip decimals: equal bit for bit
            np.testing.assert_array_equal(values, cli_traj[key], err_msg=key)
    assert flown["ltsg"].summary["bisections_avoided"] > 0.5


def test_a_nominal_mission_has_its_histories(leo):
    m = ltsg.simulate(leo)
    assert m.success and m.status == "success"
    t = m.trajectory
    n = t["t_s"].shape[0]
    assert t["deputy_eci"].shape == (n, 6) and t["u_km_s2"].shape == (n, 3)
    assert np.all(np.diff(t["t_s"]) == leo.dt_s)
    assert t["t_back_s"][0] < 0 and t["t_back_s"][-1] == 0.0  # -V-bar: t_back <= 0
    assert np.nanmax(t["h1"]) <= 0 and np.nanmax(t["h3_km_s"]) <= 0
    rel = m.relative_state()
    assert np.linalg.norm(rel[-1, :3]) < 1e-3
    u = m.updates
    assert len(u["termination"]) == m.summary["active_updates"]
    assert m.summary["violations"] == 0


def test_without_trajectory_the_summary_is_unchanged(leo):
    a = ltsg.simulate(leo, governor="none")
    b = ltsg.simulate(leo, governor="none", record_trajectory=False)
    assert b.trajectory["t_s"].shape == (0,)
    assert without_timings(a.summary) == without_timings(b.summary)


def test_an_infeasible_start_raises_input_error_naming_the_key(leo):
    # 10 m from the Chief, outside the line-of-sight cone (-V-bar approach, Deputy ahead)
    sc = leo.with_overrides({"deputy.dr_eci_km": [0.0, 0.0, 0.01]})
    with pytest.raises(ltsg.InputError) as e:
        ltsg.simulate(sc)
    assert e.value.key == "deputy.dr_eci_km"
    assert e.value.file == LEO


def test_an_unknown_governor_is_named(leo):
    with pytest.raises(ltsg.InputError) as e:
        ltsg.simulate(leo, governor="pid")
    assert e.value.file == "--governor" and e.value.key == "pid"


def test_a_model_that_does_not_exist_is_a_model_error(leo, tmp_path):
    with pytest.raises(ltsg.ModelError) as e:
        ltsg.simulate(leo, governor="ltsg", models=tmp_path / "none")
    assert e.value.exit_code == 3


def test_the_gil_is_released_while_a_mission_flies(leo):
    ltsg.simulate(leo, governor="none", record_trajectory=False)  # model built
    ticks = 0
    stop = threading.Event()

    def count():
        nonlocal ticks
        while not stop.is_set():
            ticks += 1
            time.sleep(0.001)

    th = threading.Thread(target=count)
    th.start()
    time.sleep(0.05)
    before = ticks
    t0 = time.perf_counter()
    ltsg.simulate(leo, governor="tsg", record_trajectory=False)
    flight_s = time.perf_counter() - t0
    during = ticks - before
    stop.set()
    th.join()
    # with the GIL held by the call, the thread could not run at all until it returned (C++
    # does not yield it); released, it wakes every ~1 ms (fewer on a loaded machine)
    assert during >= 5, (during, flight_s)


def test_a_model_of_another_scenario_is_a_model_error(leo):
    from conftest import SOURCE_DIR
    import os
    with pytest.raises(ltsg.ModelError) as e:
        ltsg.simulate(leo, governor="ltsg", models=os.path.join(SOURCE_DIR, "models", "molniya"))
    assert "molniya" in e.value.file


def test_to_pandas_has_the_csv_columns(leo):
    pd = pytest.importorskip("pandas")
    df = ltsg.simulate(leo, governor="none").to_pandas()
    assert isinstance(df, pd.DataFrame) and "deputy_x_km" in df.columns


@pytest.mark.parametrize("run_index", [1.5, 1.0, "1", True, -1, 2**64])
def test_a_run_index_that_is_not_an_exact_integer_is_refused(leo, run_index):
    with pytest.raises(ltsg.InputError, match="run_index"):
        ltsg.simulate(leo, run_index=run_index, record_trajectory=False)


def test_the_mpc_peer_flies_beside_the_governors_and_matches_the_cli(cli, leo, tmp_path):
    sc = leo.with_overrides({"mission.duration_periods": 0.6})
    out = tmp_path / "cli"
    run_cli(cli, "simulate", LEO, "--governor", "tsg,mpc", "--set", "mission.duration_periods=0.6",
            "--out", str(out), "--quiet")
    flown = ltsg.simulate(sc, governor=["tsg", "mpc"])
    m = flown["mpc"]
    assert without_timings(m.summary) == without_timings(read_json(out / "mpc" / "summary.json"))
    assert m.success and m.summary["violations"] == 0
    assert m.summary["contact_time_s"] is not None and m.summary["dock_time_s"] is None
    assert m.summary["lp_solves"] == -(-m.summary["steps"] // 30)  # one plan per 30 s
    assert np.all(m.trajectory["t_back_s"] == 0.0)
    # The MPC burns a fraction of the TSG's fuel on this start (docs/peers.md).
    assert m.summary["delta_v_km_s"] < 0.5 * flown["tsg"].summary["delta_v_km_s"]


def test_the_step_by_step_governor_refuses_the_mpc(leo):
    with pytest.raises(ValueError, match="thrust itself"):
        ltsg.Governor(leo, "mpc")
