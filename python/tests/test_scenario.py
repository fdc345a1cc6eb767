# SPDX-License-Identifier: MIT
# Scenarios from Python: files, overrides, dicts, and the CLI's validation and messages.
import os

import numpy as np
import pytest

import ltsg
from conftest import LEO, SOURCE_DIR


def test_loads_a_file_with_its_hash_and_resolved_keys(leo):
    assert leo.name == "leo"
    assert leo.source == LEO
    assert len(leo.hash) == 64
    d = leo.to_dict()
    assert d["controller"]["dt_s"] == leo.dt_s == 1.0
    assert leo.update_period_s == 10.0


def test_overrides_from_a_dict_are_applied_and_change_the_hash(leo):
    sc = ltsg.load_scenario(LEO, {"governor.tolerance_s": 1e-5, "mission.duration_periods": 1.5})
    d = sc.to_dict()
    assert d["governor"]["tolerance_s"] == 1e-5
    assert d["mission"]["duration_periods"] == 1.5
    assert sc.hash != leo.hash
    # numpy scalars, booleans and lists are written as TOML values too
    sc2 = leo.with_overrides({"governor.tolerance_s": np.float64(1e-5),
                              "mission.duration_periods": 1.5})
    assert sc2.hash == sc.hash


def test_a_scenario_rebuilt_from_its_dict_is_the_same_scenario(leo):
    again = ltsg.Scenario.from_dict(leo.to_dict(), source=LEO)
    assert again.hash == leo.hash
    assert again.resolved_toml == leo.resolved_toml


def test_from_toml_names_its_source_in_errors():
    with open(LEO, encoding="utf-8") as f:
        text = f.read()
    with pytest.raises(ltsg.InputError) as e:
        ltsg.Scenario.from_toml(text.replace("[chief]", "[chief]\nbogus_key = 1"), "mine.toml")
    assert e.value.file == "mine.toml"
    assert e.value.key == "chief.bogus_key"
    assert "unknown key" in e.value.reason


def test_a_missing_file_names_the_file():
    with pytest.raises(ltsg.InputError) as e:
        ltsg.load_scenario("/nonexistent/leo.toml")
    assert e.value.file == "/nonexistent/leo.toml"
    assert e.value.exit_code in (2, 5)


@pytest.mark.parametrize("overrides,key,reason", [
    ({"governor.tolerance_s": -1.0}, "governor.tolerance_s", "must be > 0"),
    ({"governor.tolerance_z": 1}, "governor.tolerance_z", "did you mean 'governor.tolerance_s'"),
    ({"controller.dt_s": "one"}, "controller.dt_s", ""),
    ({"deputy.dr_eci_km": [1.0, float("nan"), 0.0]}, "deputy.dr_eci_km", ""),
])
def test_bad_overrides_raise_input_error_naming_file_key_and_reason(overrides, key, reason):
    with pytest.raises(ltsg.InputError) as e:
        ltsg.load_scenario(LEO, overrides)
    err = e.value
    assert isinstance(err, ValueError)  # an InputError is a ValueError
    assert err.key == key or err.key.startswith(key + "["), str(err)
    assert LEO in err.file
    assert reason in err.reason
    assert err.exit_code == 2
    assert key in str(err)


def test_the_messages_are_the_clis(cli):
    import subprocess
    r = subprocess.run([cli, "simulate", LEO, "--set", "governor.tolerance_s=-1", "--out",
                        os.devnull + "-never"], capture_output=True, text=True, check=False)
    assert r.returncode == 2
    with pytest.raises(ltsg.InputError) as e:
        ltsg.load_scenario(LEO, {"governor.tolerance_s": -1})
    assert str(e.value) in r.stderr
    assert "governor.tolerance_s: = -1.0: must be > 0" in str(e.value)


def test_an_unsupported_value_type_is_named():
    with pytest.raises(ltsg.InputError) as e:
        ltsg.load_scenario(LEO, {"governor.tolerance_s": object()})
    assert e.value.key == "governor.tolerance_s"


def test_scenarios_of_the_tree_all_load():
    for name in sorted(os.listdir(os.path.join(SOURCE_DIR, "scenarios"))):
        if name.endswith(".toml"):
            assert ltsg.load_scenario(os.path.join(SOURCE_DIR, "scenarios", name)).name


@pytest.mark.parametrize("value", [2**64, np.uint64(2**64 - 1)])
def test_an_integer_override_out_of_range_is_named_not_called_a_string(value):
    with pytest.raises(ltsg.InputError, match="out of the range of a TOML integer") as e:
        ltsg.load_scenario(LEO, {"controller.substeps": value})
    assert e.value.key == "controller.substeps"
