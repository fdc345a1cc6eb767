# SPDX-License-Identifier: MIT
# Missions in the user's terms: the shipped data found by ltsg.data, a start in VNB on an orbit
# of one's own, the rotating frames, an epoch, the CCSDS OEM written and read back (time tags
# checked against astropy), simulate(out=) and report().
import math
import os

import numpy as np
import pytest

import ltsg


def my_orbit_toml(tmp_path, start_lines, epoch="2027-03-01T12:00:00 UTC"):
    """The shipped LEO file on a sun-synchronous-like orbit of my own, its start replaced."""
    text = open(ltsg.data.scenario("leo"), encoding="utf-8").read()
    out = []
    for line in text.splitlines():
        key = line.split("=")[0].strip()
        if key == "a_km":
            line = "a_km = 7078.0"
        elif key == "e":
            line = "e = 0.012"
        elif key == "i_rad":
            line = "i_rad = 1.7209"
        elif key == "name":
            line = f'name = "mine"\nepoch = "{epoch}"'
        elif key == "dr_eci_km":
            line = start_lines
        elif key == "dv_eci_km_s":
            continue
        out.append(line)
    path = tmp_path / "mine.toml"
    path.write_text("\n".join(out) + "\n")
    return path


def test_data_finds_the_shipped_scenarios_and_models():
    assert {"leo", "molniya"} <= set(ltsg.data.scenarios())
    assert os.path.isfile(ltsg.data.scenario("leo"))
    assert os.path.isfile(os.path.join(ltsg.data.models("leo"), "model.json"))
    with pytest.raises(ltsg.InputError, match="no scenario 'nowhere'"):
        ltsg.data.scenario("nowhere")


def test_frames_round_trip_and_mean_what_they_say():
    chief = ltsg.frames.elements_to_state(7078.0, 0.012, 1.7209, 0.3, 0.2, 0.1)
    rel = np.array([-20.0, 0.0, -1.0, 0.001, 0.0, 0.0])
    x = ltsg.frames.from_vnb(chief, rel)
    np.testing.assert_allclose(ltsg.frames.to_vnb(chief, x), rel, atol=1e-12)
    v_hat = chief[3:] / np.linalg.norm(chief[3:])
    assert abs(np.dot(x[:3] - chief[:3], v_hat) + 20.0) < 1e-9  # behind along -v
    lvlh = ltsg.frames.to_lvlh(chief, x)
    assert lvlh[0] < -0.9  # 1 km below: radial
    np.testing.assert_allclose(ltsg.frames.from_lvlh(chief, lvlh), x, atol=1e-9)
    el = ltsg.frames.state_to_elements(chief)
    assert abs(el["a_km"] - 7078.0) < 1e-6 and abs(el["e"] - 0.012) < 1e-12
    # Rows: (n, 6) against one Chief.
    many = ltsg.frames.to_vnb(chief, np.stack([x, x]))
    assert many.shape == (2, 6)
    with pytest.raises(ValueError, match=r"shape \(6,\) or \(n, 6\)"):
        ltsg.frames.to_vnb(chief, np.zeros(5))


def test_a_vnb_start_on_my_orbit_flies_and_its_oem_reads_back(tmp_path):
    astropy_time = pytest.importorskip("astropy.time")
    path = my_orbit_toml(tmp_path, "dr_vnb_km = [-20.0, 0.0, -1.0]\ndv_vnb_km_s = [0.0, 0.0, 0.0]")
    sc = ltsg.load_scenario(path)
    m = ltsg.simulate(sc, governor="tsg")
    assert m.success and m.summary["violations"] == 0
    assert m.summary["epoch"] == "2027-03-01T12:00:00 UTC"
    t = m.trajectory
    np.testing.assert_allclose(t["rel_position_vnb_km"][0], [-20.0, 0.0, -1.0], atol=1e-9)
    np.testing.assert_allclose(t["rel_velocity_vnb_km_s"][0], [0.0, 0.0, 0.0], atol=1e-12)
    assert t["rel_position_lvlh_km"][0][0] < -0.9
    # The rotating-frame velocity is the derivative of the rotating-frame position: central
    # differences over dt = 1 s of a thrust held per step differ by at most u_max dt / 2.
    d = np.gradient(t["rel_position_vnb_km"][:200], t["t_s"][:200], axis=0)
    assert np.max(np.abs(d[5:-5] - t["rel_velocity_vnb_km_s"][:200][5:-5])) < 0.5 * 5e-4 * 1.0

    oem_path = m.write_oem(tmp_path / "mine.oem")
    oem = ltsg.read_oem(oem_path)
    assert oem.header["CCSDS_OEM_VERS"] == "2.0"
    assert [s.name for s in oem.segments] == ["CHIEF", "DEPUTY", "VIRTUAL TARGET"]
    for name, key in (("CHIEF", "chief_eci"), ("DEPUTY", "deputy_eci"),
                      ("VIRTUAL TARGET", "target_eci")):
        seg = oem[name]
        assert seg.meta["TIME_SYSTEM"] == "UTC" and seg.meta["CENTER_NAME"] == "EARTH"
        np.testing.assert_array_equal(seg.states, t[key])  # shortest round-trip decimals
    # Time tags against astropy: epoch + t_s, in UTC.
    epoch = astropy_time.Time("2027-03-01T12:00:00", scale="utc")
    tags = astropy_time.Time(oem["DEPUTY"].epochs, scale="utc")
    elapsed = (tags - epoch).sec
    assert np.max(np.abs(elapsed - t["t_s"])) < 1e-6
    assert oem["DEPUTY"].meta["STOP_TIME"] == oem["DEPUTY"].epochs[-1]


def test_time_tags_cross_a_leap_second_as_astropy_does():
    astropy_time = pytest.importorskip("astropy.time")
    epoch = "2016-12-31T23:59:50 UTC"
    for dt in (0.0, 9.5, 10.0, 10.5, 11.0, 15.25, 86400.0):
        ours = ltsg.frames.calendar_after(epoch, dt, 3)
        theirs = (astropy_time.Time("2016-12-31T23:59:50", scale="utc")
                  + astropy_time.TimeDelta(dt, format="sec")).utc.isot
        assert ours == theirs, dt
    tdb = ltsg.frames.calendar_after("2000-01-01T12:00:00 TDB", 3600.5, 1)
    assert tdb == "2000-01-01T13:00:00.5"
    with pytest.raises(ValueError, match="no time scale"):
        ltsg.frames.calendar_after("2000-01-01T12:00:00", 0.0)


def test_a_mission_without_an_epoch_says_so(leo):
    m = ltsg.simulate(leo, governor="none")
    with pytest.raises(ltsg.InputError) as e:
        m.oem_text()
    assert e.value.key == "scenario.epoch"


def test_simulate_out_writes_what_the_cli_writes_and_report_reads_it(tmp_path):
    path = my_orbit_toml(tmp_path, "dr_lvlh_km = [-1.0, -20.0, 0.0]\ndv_lvlh_km_s = [0.0, 0.0, 0.0]",
                         epoch="2027-03-01T12:00:00 TDB")
    sc = ltsg.load_scenario(path, {"mission.duration_periods": 0.5})
    out = tmp_path / "out"
    flown = ltsg.simulate(sc, governor="tsg,none", out=out)
    for g in ("tsg", "none"):
        for f in ("trajectory.csv", "summary.json", "ephemeris.oem", "config.resolved.toml"):
            assert (out / g / f).is_file(), (g, f)
        assert ltsg.read_oem(out / g / "ephemeris.oem")["CHIEF"].meta["TIME_SYSTEM"] == "TDB"
        assert ltsg.read_summary(out / g)["violations"] == flown[g].summary["violations"]
        back = ltsg.read_trajectory(out / g)
        for key, values in flown[g].trajectory.items():
            np.testing.assert_array_equal(values, back[key], err_msg=key)
    files = ltsg.report(out)
    md = open(files["markdown"], encoding="utf-8").read()
    assert "## Results" in md and "Table 3" not in md  # not the paper's orbit
    assert "| none | 1 |" in md and "| - | - |" in md  # no update times for none
    assert "| Deputy mean start | VNB [-20" in md and "2027-03-01T12:00:00 TDB" in md
    assert os.path.getsize(files["html"]) > 1_000_000
    # out= belongs to simulate outputs only.
    (tmp_path / "mine_files").mkdir()
    (tmp_path / "mine_files" / "notes.txt").write_text("mine")
    with pytest.raises(ltsg.InputError, match="other content"):
        ltsg.simulate(sc, governor="tsg", out=tmp_path / "mine_files")
    assert math.isfinite(flown["tsg"].summary["delta_v_km_s"])


def test_overrides_of_another_form_replace_the_files_start():
    sc = ltsg.load_scenario(ltsg.data.scenario("leo"), {
        "deputy.dr_vnb_km": [-20.0, 0.0, -1.0], "deputy.dv_vnb_km_s": [0.0, 0.0, 0.0]})
    c = sc.to_dict()["chief"]
    chief = ltsg.frames.elements_to_state(c["a_km"], c["e"], c["i_rad"], c["raan_rad"],
                                          c["argp_rad"], c["nu0_rad"], c["mu_km3_s2"])
    rel = ltsg.frames.to_vnb(chief, sc.deputy_start(), c["mu_km3_s2"])
    np.testing.assert_allclose(rel, [-20.0, 0.0, -1.0, 0.0, 0.0, 0.0], atol=1e-9)
    with pytest.raises(ltsg.InputError, match="needs deputy.dr_vnb_km, deputy.dv_vnb_km_s"):
        ltsg.load_scenario(ltsg.data.scenario("leo"), {"deputy.dr_vnb_km": [-20.0, 0.0, -1.0]})
