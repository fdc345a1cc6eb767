# SPDX-License-Identifier: MIT
# ltsg.campaign: the CLI's campaigns from Python, deterministic, with progress and Ctrl-C.
import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

import ltsg
from conftest import LEO, read_json, run_cli


def test_results_are_the_clis_whatever_the_jobs(cli, leo, tmp_path):
    run_cli(cli, "campaign", LEO, "--runs", "4", "--governor", "tsg,ltsg", "--seed", "3",
            "--jobs", "2", "--out", str(tmp_path / "cli"), "--quiet")
    seen = []
    c = ltsg.campaign(leo, runs=4, governor="tsg,ltsg", seed=3, jobs=1,
                      out=tmp_path / "py", progress=seen.append)
    assert c.results_sha256 == read_json(tmp_path / "cli" / "summary.json")["results_sha256"]
    assert [p.done for p in seen] == list(range(0, 9)) and seen[-1].total == 8  # 0: the start
    assert len(c.records()) == 8 and len(c.records("ltsg")) == 4
    t = c.table("tsg")
    assert t["success"].all() and t["violations"].sum() == 0
    assert c.summary["governors"]["tsg"]["runs"] == 4


def test_an_existing_campaign_is_not_overwritten(leo, tmp_path):
    ltsg.campaign(leo, runs=1, out=tmp_path / "c")
    with pytest.raises(ltsg.InputError) as e:
        ltsg.campaign(leo, runs=2, out=tmp_path / "c")
    assert str(tmp_path / "c") in e.value.file
    with pytest.raises(ltsg.InputError) as e:  # nor continued as another campaign
        ltsg.campaign(leo, runs=2, out=tmp_path / "c", resume=True)
    assert e.value.key == "runs"
    assert ltsg.campaign(leo, runs=1, out=tmp_path / "c", resume=True).runs == 1


def test_an_exception_in_the_callback_stops_the_campaign_and_keeps_its_records(leo, tmp_path):
    class Stop(Exception):
        pass

    def progress(p):
        if p.done == 2:
            raise Stop()

    with pytest.raises(Stop):
        ltsg.campaign(leo, runs=12, jobs=1, out=tmp_path / "c", progress=progress)
    kept = os.listdir(tmp_path / "c" / "runs" / "tsg")
    assert 2 <= len([f for f in kept if f.endswith(".json")]) < 12
    assert ltsg.campaign(leo, runs=12, jobs=1, out=tmp_path / "c", resume=True).runs == 12


CHILD = textwrap.dedent("""
    import sys, ltsg
    def progress(p):
        if p.done > 0:
            print("done", p.done, flush=True)
    try:
        ltsg.campaign(sys.argv[1], runs=40, jobs=1, seed=5, out=sys.argv[2], progress=progress)
    except KeyboardInterrupt:
        print("interrupted", flush=True)
        sys.exit(130)
    print("finished", flush=True)
""")


def test_ctrl_c_stops_cleanly_keeps_finished_runs_and_resume_gives_the_same_results(
        leo, tmp_path):
    out = tmp_path / "c"
    child = subprocess.Popen([sys.executable, "-c", CHILD, LEO, str(out)],
                             stdout=subprocess.PIPE, text=True, env=os.environ.copy())
    line = child.stdout.readline()  # the first finished run
    assert line.startswith("done"), line
    t0 = time.monotonic()
    child.send_signal(signal.SIGINT)
    rest = child.stdout.read()
    child.wait(timeout=60)
    stopped_s = time.monotonic() - t0
    assert child.returncode == 130, rest
    assert "interrupted" in rest and "finished" not in rest
    assert stopped_s < 30  # the run in flight finishes, no new one starts
    records = [f for f in os.listdir(out / "runs" / "tsg") if f.endswith(".json")]
    assert 1 <= len(records) < 40
    resumed = ltsg.campaign(leo, runs=40, jobs=2, seed=5, out=out, resume=True)
    straight = ltsg.campaign(leo, runs=40, jobs=2, seed=5, out=tmp_path / "straight")
    assert resumed.results_sha256 == straight.results_sha256


def test_a_campaign_directory_written_by_the_cli_reads_back(cli, tmp_path):
    run_cli(cli, "campaign", LEO, "--runs", "2", "--governor", "tsg", "--retain", "full",
            "--out", str(tmp_path / "c"), "--quiet")
    c = ltsg.read_campaign(tmp_path / "c")
    assert c.governors == ["tsg"] and c.runs == 2
    traj = c.trajectory(1, "tsg")
    assert traj["deputy_eci"].shape[1] == 6
    assert c.records()[1]["run_index"] == 1


@pytest.mark.parametrize("jobs", [-1, 1.5])
def test_negative_or_fractional_jobs_are_refused(leo, tmp_path, jobs):
    with pytest.raises(ltsg.InputError, match="jobs"):
        ltsg.campaign(leo, runs=2, jobs=jobs, out=tmp_path / "c")
    assert not (tmp_path / "c").exists()


def test_the_default_directory_keeps_a_hostile_name_inside_out(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    sc = ltsg.load_scenario(LEO, {"scenario.name": "../../x", "mission.duration_periods": 0.2})
    ltsg.campaign(sc, runs=1, jobs=1)
    assert (tmp_path / "out" / "campaign-_.._x" / "summary.json").exists()
