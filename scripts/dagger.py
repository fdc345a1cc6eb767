#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""DAgger rounds for the time-shift predictor (docs/learning.md, "Learning from its own flights").

Round 0 trains on the TSG dataset. Round r flies the L-TSG of model r-1 from the TSG dataset's
starts, labels every update with the TSG's shift from that state (ltsg dataset --relabel-with),
and trains model r on the TSG dataset and every relabelled one. Every model is flown in 100-run
campaigns (TSG and L-TSG in one run) under the paper's Algorithm 1 and the scenario's rule, and
the figures go to OUT/rounds.md and OUT/rounds.csv after each round.

Resumable: every step is an ltsg command run with --resume, and a finished step is skipped, so
rerunning the same command after an interruption continues where it stopped.

  scripts/dagger.py --scenario scenarios/leo.toml --config configs/leo.toml \\
      --base data/leo-500.h5 --rounds 2 --out data/dagger/leo
"""

import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import tomllib

# Algorithm 1 as written (SPEC §6 defaults): no trend extrapolation, N1 = 5, N2 = 3.
PAPER_RULE = ["learning.hybrid_extrapolate=false", "learning.hybrid_n1=5", "learning.hybrid_n2=3"]
RULES = {"paper": PAPER_RULE, "scenario": []}

COLUMNS = [
    "round", "rule", "seed", "runs", "tsg_successes", "ltsg_successes", "violations",
    "bisections_avoided", "proposals_verified", "proposals_rejected", "verified_share",
    "tsg_delta_v_km_s", "ltsg_delta_v_km_s", "delta_v_ratio", "tsg_update_ms", "ltsg_update_ms",
    "results_sha256",
]


def default_ltsg():
    here = os.path.dirname(os.path.abspath(__file__))
    built = os.path.join(os.path.dirname(here), "build", "apps", "ltsg", "ltsg")
    return built if os.path.exists(built) else (shutil.which("ltsg") or "ltsg")


def run(cmd, log):
    log(" ".join(cmd))
    start = time.monotonic()
    rc = subprocess.call(cmd)
    if rc == 130 or rc == -signal.SIGINT:
        log("interrupted; rerun the same command to continue")
        sys.exit(130)
    if rc != 0:
        sys.exit(f"dagger.py: `{' '.join(cmd)}` failed with exit code {rc}")
    return time.monotonic() - start


def write_atomic(path, text):
    tmp = f"{path}.tmp.{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


def dataset_identity(ltsg, path):
    """(seed, trajectories) of a TSG dataset, from `ltsg inspect` (which validates it)."""
    out = subprocess.run([ltsg, "inspect", path], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"dagger.py: --base: {out.stderr.strip() or path + ': cannot be inspected'}")
    seed = re.search(r"schema 1, scenario .*, seed (\d+),", out.stdout)
    count = re.search(r"^  (\d+) trajectories", out.stdout, re.M)
    if not seed or not count:
        sys.exit(f"dagger.py: --base: {path}: not a TSG dataset (schema 1):\n{out.stdout}")
    return int(seed.group(1)), int(count.group(1))


def figures(summary_path, rnd, rule, seed):
    s = json.load(open(summary_path, encoding="utf-8"))
    g = s["governors"]
    tsg, lt = g["tsg"], g["ltsg"]
    verified, rejected = lt["learned_verified"], lt["learned_rejected"]
    return {
        "round": rnd, "rule": rule, "seed": seed, "runs": s["runs"],
        "tsg_successes": tsg["successes"], "ltsg_successes": lt["successes"],
        "violations": tsg["violations_total"] + lt["violations_total"],
        "bisections_avoided": lt["bisections_avoided"],
        "proposals_verified": verified, "proposals_rejected": rejected,
        "verified_share": verified / (verified + rejected) if verified + rejected else 0.0,
        "tsg_delta_v_km_s": tsg["delta_v_mean_km_s"], "ltsg_delta_v_km_s": lt["delta_v_mean_km_s"],
        "delta_v_ratio": lt["delta_v_mean_km_s"] / tsg["delta_v_mean_km_s"],
        "tsg_update_ms": 1e3 * tsg["update_time_mean_s"],
        "ltsg_update_ms": 1e3 * lt["update_time_mean_s"],
        "results_sha256": s["results_sha256"][:16],
    }


def lag(path, near_km):
    """Per phase of a relabelled dataset: samples, the share where the expert would move the
    shift closer to 0 than the flown one, and the mean of that step (s). None without h5py."""
    try:
        import h5py
        import numpy as np
    except ImportError:
        return None
    with h5py.File(path, "r") as f:
        label, prev = f["samples/t_back_s"][:], f["samples/t_back_prev_s"][:]
        dist, offset = f["samples/distance_km"][:], f["trajectories/offset"][:]
    later = np.ones(len(label), bool)
    later[offset[:-1]] = False  # t = 0: the initial shift, no shift in force yet
    step = np.abs(label) - np.abs(prev)  # < 0: the expert is closer to 0
    out = {}
    for phase, sel in (("far", later & (dist > near_km)), ("near", later & (dist <= near_km))):
        raise_ = sel & (step < -1e-10)
        out[phase] = (int(sel.sum()), float(raise_.sum() / max(sel.sum(), 1)),
                      float(-step[raise_].mean()) if raise_.any() else 0.0)
    return out


def table(rows, seconds, lags):
    md = ["# DAgger rounds", "",
          "Written by scripts/dagger.py (docs/learning.md, \"Learning from its own flights\"). "
          "Rule `paper`: Algorithm 1 (N1 = 5, N2 = 3, no extrapolation); `scenario`: the "
          "scenario's own rule. Delta-V: mean over the runs; ratio L-TSG / TSG.", "",
          "| round | rule | seed | successes TSG / L-TSG | violations | bisections avoided | "
          "proposals verified / rejected (share) | delta-V TSG / L-TSG (km/s, ratio) | "
          "mean update TSG / L-TSG (ms) |",
          "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        md.append(
            f"| {r['round']} | {r['rule']} | {r['seed']} | {r['tsg_successes']} / "
            f"{r['ltsg_successes']} of {r['runs']} | {r['violations']} | "
            f"{100 * r['bisections_avoided']:.1f} % | {r['proposals_verified']:,} / "
            f"{r['proposals_rejected']:,} ({100 * r['verified_share']:.1f} %) | "
            f"{r['tsg_delta_v_km_s']:.3f} / {r['ltsg_delta_v_km_s']:.3f} "
            f"({r['delta_v_ratio']:.3f}) | {r['tsg_update_ms']:.3f} / {r['ltsg_update_ms']:.3f} |")
    if lags:
        md += ["", "Where the flown L-TSG lags the expert (relabelled dataset of round r, flown by "
               "model r-1): updates, share where the TSG would move the shift closer to 0, "
               "mean such step.", "",
               "| round | far: updates / expert closer / mean step (s) | near: updates / expert "
               "closer / mean step (s) |", "|---|---|---|"]
        for rnd, lg in sorted(lags.items()):
            md.append(f"| {rnd} | " + " | ".join(
                f"{lg[p][0]:,} / {100 * lg[p][1]:.1f} % / {lg[p][2]:.4f}" for p in ("far", "near"))
                + " |")
    md += ["", "| step | wall time (s) |", "|---|---|"]
    md += [f"| {k} | {v:.0f} |" for k, v in seconds.items()]
    return "\n".join(md) + "\n"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog=__doc__.split("\n\n", 1)[1])
    p.add_argument("--scenario", required=True, help="scenario TOML the base dataset was flown with")
    p.add_argument("--config", required=True, help="training configuration TOML (every round)")
    p.add_argument("--base", required=True, help="TSG dataset (ltsg dataset) of round 0")
    p.add_argument("--rounds", type=int, default=2, help="relabel-and-retrain rounds (>= 1)")
    p.add_argument("--out", required=True, help="directory for datasets, models and campaigns")
    p.add_argument("--fly-rule", choices=sorted(RULES), default="paper",
                   help="rule the L-TSG flies while relabelling (default: paper)")
    p.add_argument("--eval-seeds", default="1,2", help="campaign seeds, comma-separated")
    p.add_argument("--eval-runs", type=int, default=100, help="runs per campaign (0: none)")
    p.add_argument("--eval-rules", default="paper,scenario", help="rules the campaigns fly")
    p.add_argument("--epoch-budget", choices=["round-0", "union"], default="round-0",
                   help="round-0 (default): an epoch of round r sees every (r+1)-th window of the "
                        "union, rotating, so that it costs what an epoch of round 0 does; "
                        "union: every window")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    p.add_argument("--ltsg", default=default_ltsg(), help="ltsg executable")
    p.add_argument("--install", metavar="DIR",
                   help="copy the last round's model to DIR, replacing it once the copy is complete "
                        "(e.g. models/leo)")
    p.add_argument("--quiet", action="store_true", help="less progress output")
    a = p.parse_args()
    if a.rounds < 1:
        p.error("--rounds must be >= 1")
    rules = [r for r in a.eval_rules.split(",") if r]
    for r in rules:
        if r not in RULES:
            p.error(f"--eval-rules: unknown rule {r!r} (available: {', '.join(sorted(RULES))})")
    seeds = [int(s) for s in a.eval_seeds.split(",") if s]
    os.makedirs(a.out, exist_ok=True)

    def log(line):
        print(f"dagger: {line}", flush=True)

    quiet = ["--quiet"] if a.quiet else []
    seed, trajectories = dataset_identity(a.ltsg, a.base)
    with open(a.config, "rb") as f:
        stride = int(tomllib.load(f).get("training", {}).get("train_stride", 1))
    with open(a.scenario, "rb") as f:
        near_km = float(tomllib.load(f).get("learning", {}).get("near_distance_km", 1.0))
    # Wall times of the steps, kept across reruns (a resumed step adds its new time).
    timings = os.path.join(a.out, "timings.json")
    seconds = json.load(open(timings, encoding="utf-8")) if os.path.exists(timings) else {}
    rows, data, lags = [], [a.base], {}

    def timed(step, cmd):
        seconds[step] = seconds.get(step, 0) + run(cmd, log)
        write_atomic(timings, json.dumps(seconds, indent=1) + "\n")

    for rnd in range(0, a.rounds + 1):
        model = os.path.join(a.out, f"model-{rnd}")
        if rnd > 0:
            rel = os.path.join(a.out, f"relabel-{rnd}.h5")
            if not os.path.exists(rel):
                cmd = [a.ltsg, "dataset", a.scenario, "--relabel-with",
                       os.path.join(a.out, f"model-{rnd - 1}"), "--round", str(rnd), "--seed",
                       str(seed), "--trajectories", str(trajectories), "--jobs", str(a.jobs),
                       "--out", rel, "--resume"] + quiet
                for kv in RULES[a.fly_rule]:
                    cmd += ["--set", kv]
                timed(f"relabel {rnd}", cmd)
            data.append(rel)
            lg = lag(rel, near_km)
            if lg:
                lags[rnd] = lg
        if not os.path.exists(os.path.join(model, "model.json")):
            timed(
                f"train {rnd}",
                [a.ltsg, "train", "--data", ",".join(data), "--scenario", a.scenario, "--config",
                 a.config, "--out", model, "--jobs", str(min(a.jobs, 3)), "--resume"]
                + (["--train-stride", str(stride * len(data))] if a.epoch_budget == "round-0"
                   else []) + quiet)
        for rule in rules:
            for s in seeds if a.eval_runs > 0 else []:
                camp = os.path.join(a.out, "campaigns", f"round-{rnd}-{rule}-seed-{s}")
                summary = os.path.join(camp, "summary.json")
                if not os.path.exists(summary):
                    cmd = [a.ltsg, "campaign", a.scenario, "--runs", str(a.eval_runs),
                           "--governor", "tsg,ltsg", "--models", model, "--seed", str(s),
                           "--jobs", str(a.jobs), "--retain", "summary", "--out", camp,
                           "--resume"] + quiet
                    for kv in RULES[rule]:
                        cmd += ["--set", kv]
                    timed(f"campaigns {rnd}", cmd)
                rows.append(figures(summary, rnd, rule, s))
        if a.eval_runs > 0:  # without campaigns the tables of an earlier evaluation stay
            lines = [",".join(COLUMNS)] + [",".join(str(r[c]) for c in COLUMNS) for r in rows]
            write_atomic(os.path.join(a.out, "rounds.csv"), "\n".join(lines) + "\n")
            write_atomic(os.path.join(a.out, "rounds.md"), table(rows, seconds, lags))
        log(f"round {rnd} done: {model}")
    if a.install:
        install(os.path.join(a.out, f"model-{a.rounds}"), a.install)
        log(f"installed model-{a.rounds} as {a.install}")
    return 0


def install(model, target):
    """Replaces `target` by a copy of `model` in one rename (the old one removed after).

    The copy is named after `target` (model.json "name", training.md title), as `ltsg train
    --out target` would name it; the report keeps the round's directory as its origin."""
    target = os.path.normpath(target)
    tmp, old = f"{target}.tmp.{os.getpid()}", f"{target}.old.{os.getpid()}"
    shutil.rmtree(tmp, ignore_errors=True)
    shutil.copytree(model, tmp)
    rename_model(tmp, os.path.basename(model), os.path.basename(target), model)
    if os.path.exists(target):
        os.rename(target, old)
    os.rename(tmp, target)
    shutil.rmtree(old, ignore_errors=True)


def rename_model(directory, was, name, origin):
    """Sets the model name in directory/model.json and the title of its training.md."""
    path = os.path.join(directory, "model.json")
    with open(path, encoding="utf-8") as f:
        text = f.read()
    # One field edited in place: the rest of the file (weights' hashes, statistics) stays byte
    # for byte as `ltsg train` wrote it.
    field = re.compile(r'^(  "name": )"' + re.escape(was) + r'",$', flags=re.M)
    renamed, n = field.subn(lambda m: m.group(1) + json.dumps(name) + ",", text, count=1)
    if n != 1 or json.loads(renamed).get("name") != name:
        sys.exit(f"dagger.py: {path}: no top-level \"name\": \"{was}\" to rename")
    write_atomic(path, renamed)
    path = os.path.join(directory, "training.md")
    if os.path.exists(path):
        with open(path, encoding="utf-8") as f:
            lines = f.read().split("\n")
        if lines and lines[0] == f"# Training report: {was}":
            lines[0] = f"# Training report: {name}"
            lines.insert(1, f"\nDAgger: trained as `{origin}` by scripts/dagger.py.")
        write_atomic(path, "\n".join(lines))


if __name__ == "__main__":
    sys.exit(main())
