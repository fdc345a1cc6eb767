#!/usr/bin/python3
"""scripts/dagger.py end to end at toy size (docs/learning.md, "Learning from its own flights").

A 6-trajectory LEO TSG dataset, tiny networks trained for 2 epochs, one DAgger round, one 2-run
campaign per round: the loop writes its table, a rerun does nothing, a round flown twice from
scratch gives byte-identical relabelled datasets, models and campaign hashes, the round-1 model
records the union it was trained on, and bad arguments are refused with a message.

Usage: dagger_test.py LTSG_CLI WORK_DIR
"""
import csv
import json
import os
import shutil
import subprocess
import sys

CLI, WORK = sys.argv[1], sys.argv[2]
SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(SOURCE, "scripts", "dagger.py")
LEO = os.path.join(SOURCE, "scenarios", "leo.toml")
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def run(args):
    p = subprocess.run(args, capture_output=True, text=True)
    if p.returncode != 0:
        print(p.stdout[-4000:], p.stderr[-4000:])
    return p


def read(path):
    with open(path, "rb") as f:
        return f.read()


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
base = os.path.join(WORK, "base.h5")
p = run([CLI, "dataset", LEO, "--trajectories", "6", "--seed", "4", "--jobs", "2", "--quiet",
         "--out", base])
check(p.returncode == 0, "TSG dataset of 6 trajectories")
config = os.path.join(WORK, "train.toml")
with open(config, "w", encoding="utf-8") as f:
    f.write("[training]\nmax_epochs = 2\nverify_windows = 20\n"
            "[far]\nhidden = 8\n[near]\nhidden = 8\n[initial]\nhidden = 8\n")


def loop(out, *extra):
    return run([sys.executable, SCRIPT, "--scenario", LEO, "--config", config, "--base", base,
                "--rounds", "1", "--out", out, "--eval-seeds", "1", "--eval-runs", "2",
                "--eval-rules", "paper", "--jobs", "2", "--ltsg", CLI, "--quiet", *extra])


a, b = os.path.join(WORK, "a"), os.path.join(WORK, "b")
p = loop(a)
check(p.returncode == 0, "dagger.py --rounds 1 exits 0")
for name in ("model-0/model.json", "relabel-1.h5", "model-1/model.json", "rounds.md",
             "rounds.csv"):
    check(os.path.exists(os.path.join(a, name)), f"writes {name}")
rows = list(csv.DictReader(open(os.path.join(a, "rounds.csv"), encoding="utf-8")))
check([r["round"] for r in rows] == ["0", "1"], "one table row per round")
check(all(r["violations"] == "0" for r in rows), "no violation in any round")
check(all(int(r["ltsg_successes"]) <= 2 and r["runs"] == "2" for r in rows), "2 runs per row")
md = open(os.path.join(a, "rounds.md"), encoding="utf-8").read()
check("| 1 | paper | 1 |" in md, "rounds.md has the round-1 row")
check("Where the flown L-TSG lags the expert" in md and "\n| 1 | " in md.split("lags")[1],
      "rounds.md has round 1's lag behind the expert")

# The relabelled dataset: schema 2, flown by model-0 in round 1, the base's starts and split.
p = run([CLI, "inspect", os.path.join(a, "relabel-1.h5")])
check(p.returncode == 0 and "schema 2" in p.stdout and "flown by model-0" in p.stdout
      and "round 1" in p.stdout and "extrapolate=0" in p.stdout,
      "inspect shows the relabelled provenance")
check("6 trajectories" in p.stdout, "relabelled from the base's 6 starts")

# Round 1 trained on the union, with the epoch cost of round 0 (every 2nd window).
setup = json.load(open(os.path.join(a, "model-1", "model.json"), encoding="utf-8"))
base_hash = json.load(open(os.path.join(a, "model-0", "model.json"),
                           encoding="utf-8"))["dataset_sha256"]
check(f"dataset={base_hash}+" in setup["training_setup"], "model-1 records the union's hashes")
check("train_stride=2" in setup["training_setup"], "model-1 trained with train_stride 2")
check(setup["dataset_sha256"] != base_hash, "model-1's dataset hash is the union's")

# A rerun finds everything done: no ltsg command runs, the table is the same.
before = read(os.path.join(a, "rounds.csv"))
p = loop(a)
check(p.returncode == 0 and " dataset " not in p.stdout and " train " not in p.stdout
      and " campaign " not in p.stdout, "a rerun runs nothing")
check(read(os.path.join(a, "rounds.csv")) == before, "a rerun keeps rounds.csv")
installed = os.path.join(WORK, "models", "leo")
os.makedirs(installed)
open(os.path.join(installed, "stale"), "w").close()
p = loop(a, "--install", installed)
check(p.returncode == 0 and read(os.path.join(installed, "far.h5")) ==
      read(os.path.join(a, "model-1", "far.h5")), "--install copies the last round's model")
check(not os.path.exists(os.path.join(installed, "stale")), "--install replaces the old model")
with open(os.path.join(installed, "model.json"), encoding="utf-8") as f:
    check(json.load(f)["name"] == "leo", "--install names the model after its directory")
with open(os.path.join(installed, "training.md"), encoding="utf-8") as f:
    check(f.readline() == "# Training report: leo\n", "--install retitles the training report")
check(sorted(os.listdir(os.path.join(WORK, "models"))) == ["leo"], "--install leaves no temporary")

# The same round from scratch: byte for byte (timings aside).
p = loop(b)
check(p.returncode == 0, "second loop from scratch")
check(read(os.path.join(a, "relabel-1.h5")) == read(os.path.join(b, "relabel-1.h5")),
      "relabel-1.h5 byte-identical")
for phase in ("initial", "far", "near"):
    check(read(os.path.join(a, "model-1", phase + ".h5")) ==
          read(os.path.join(b, "model-1", phase + ".h5")), f"model-1/{phase}.h5 byte-identical")
rows_b = list(csv.DictReader(open(os.path.join(b, "rounds.csv"), encoding="utf-8")))
check([r["results_sha256"] for r in rows] == [r["results_sha256"] for r in rows_b],
      "campaign results_sha256 identical")

# Bad input: a relabelled file as the base, an unknown rule.
p = run([sys.executable, SCRIPT, "--scenario", LEO, "--config", config, "--base",
         os.path.join(a, "relabel-1.h5"), "--out", os.path.join(WORK, "c"), "--ltsg", CLI])
check(p.returncode != 0 and "not a TSG dataset" in p.stderr, "a relabelled base is refused")
p = run([sys.executable, SCRIPT, "--scenario", LEO, "--config", config, "--base", base,
         "--out", os.path.join(WORK, "c"), "--eval-rules", "nope", "--ltsg", CLI])
check(p.returncode == 2 and "unknown rule" in p.stderr, "an unknown rule is refused")

print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
