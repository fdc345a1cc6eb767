# SPDX-License-Identifier: MIT
# ltsg.Governor: the library's governor stepped from a Python loop.
import os
import subprocess
import sys

import numpy as np
import pytest

import ltsg
from conftest import LEO, SOURCE_DIR


def fly_in_python(scenario, kind, deputy0):
    g = ltsg.Governor(scenario, kind)
    assert g.initialize(0, deputy0)["feasible"]
    steps = int(np.ceil(2.0 * g.period_s / g.dt_s))
    x = np.array(deputy0)
    xs, t_back, unverified = [], [], 0
    for k in range(steps):
        if k > 0 and k % g.update_every_steps == 0 and not g.finished:
            unverified += g.update(k, x)["unverified"]
        u = g.control(k, x)
        xs.append(x)
        t_back.append(g.t_back_s)
        x = g.propagate(x, u)
    return np.array(xs), np.array(t_back), unverified


@pytest.mark.parametrize("kind", ["tsg", "ltsg"])
def test_a_python_loop_on_the_models_plant_flies_the_library_mission_bit_for_bit(leo, kind):
    x0 = leo.deputy_start(seed=1, run_index=5)
    xs, t_back, unverified = fly_in_python(leo, kind, x0)
    m = ltsg.simulate(leo, governor=kind, seed=1, run_index=5)
    np.testing.assert_array_equal(xs, m.trajectory["deputy_eci"])
    np.testing.assert_array_equal(t_back, m.trajectory["t_back_s"])
    assert unverified == 0 == m.summary["unverified_updates"]


def test_a_non_finite_state_is_reported_unverified_not_raised(leo):
    g = ltsg.Governor(leo, "tsg")
    x0 = leo.deputy_start()
    g.initialize(0, x0)
    held = g.t_back_s
    s = g.update(10, np.full(6, np.nan))
    assert s["unverified"] and g.t_back_s == held
    assert not g.update(20, x0)["unverified"]  # governed again on the next finite state


def test_bad_arguments_raise_clear_errors(leo):
    with pytest.raises(ltsg.InputError) as e:
        ltsg.Governor(leo, "pid")
    assert e.value.key == "pid"
    g = ltsg.Governor(leo, "tsg")
    with pytest.raises(ValueError, match="initialize"):
        g.update(10, leo.deputy_start())
    with pytest.raises(ValueError, match="6 values"):
        g.initialize(0, [1.0, 2.0, 3.0])


def test_the_own_plant_example_docks_under_j2_and_drag():
    example = os.path.join(SOURCE_DIR, "examples", "python", "own_plant.py")
    r = subprocess.run([sys.executable, example, LEO], capture_output=True, text=True,
                       check=False)
    assert r.returncode == 0, r.stdout + r.stderr
    lines = dict(line.split(None, 1) for line in r.stdout.splitlines())
    assert int(lines["violations"]) == 0 and int(lines["unverified_updates"]) == 0
    assert float(lines["final_distance_km"]) < 1e-3


def test_initialize_and_control_refuse_a_non_finite_state_and_a_bad_step(leo):
    g = ltsg.Governor(leo, "tsg")
    bad = leo.deputy_start().copy()
    bad[2] = np.nan
    with pytest.raises(ltsg.InputError, match="not finite") as e:
        g.initialize(0, bad)
    assert e.value.key == "[2]"
    g.initialize(0, leo.deputy_start())
    with pytest.raises(ltsg.InputError, match="not finite"):
        g.control(0, bad)
    for k in (-10, 10**12):
        with pytest.raises(ltsg.InputError, match="control step"):
            g.update(k, leo.deputy_start())
        with pytest.raises(ltsg.InputError, match="control step"):
            g.control(k, leo.deputy_start())
