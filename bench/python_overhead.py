#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""What the Python module adds to a mission (docs/python.md, "Overhead").

For each repetition: ltsg.simulate, then the summary dict and the numpy trajectory, timed from
Python; the C++ time of the same call (model lookup + run::Simulate, measured inside the
module) is subtracted. Reports the median and maximum overhead per governor, warm (the
Scenario's model built once) and cold (a new Scenario each time: parsing and model build
count as mission time in both). Writes JSON with --out.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_overhead.py scenarios/leo.toml
"""
import argparse
import json
import statistics
import sys
import time

import ltsg


def measure(make_scenario, governor, reps):
    overhead, core = [], []
    for _ in range(reps):
        t0 = time.perf_counter()
        sc = make_scenario()
        t1 = time.perf_counter()
        m = ltsg.simulate(sc, governor=governor)
        _ = m.summary, m.trajectory, m.updates
        total = time.perf_counter() - t1
        core.append(m.timing["core_s"])
        overhead.append(total - m.timing["core_s"])
    return {"governor": governor, "reps": reps,
            "core_median_s": statistics.median(core),
            "overhead_median_s": statistics.median(overhead),
            "overhead_max_s": max(overhead),
            "rows": int(m.trajectory["t_s"].shape[0])}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenario")
    p.add_argument("--reps", type=int, default=20)
    p.add_argument("--out")
    a = p.parse_args()
    warm = ltsg.load_scenario(a.scenario)
    warm.deputy_start()  # builds the model
    results = []
    for gov in ("none", "tsg", "ltsg"):
        results.append({"case": "warm", **measure(lambda: warm, gov, a.reps)})
    results.append({"case": "cold", **measure(lambda: ltsg.load_scenario(a.scenario), "tsg",
                                              max(3, a.reps // 4))})
    for r in results:
        print(f"{r['case']:5} {r['governor']:5} mission {1e3 * r['core_median_s']:8.2f} ms  "
              f"python overhead median {1e3 * r['overhead_median_s']:6.3f} ms, "
              f"max {1e3 * r['overhead_max_s']:6.3f} ms ({r['rows']} rows)")
    if a.out:
        with open(a.out, "w", encoding="utf-8") as f:
            json.dump({"scenario": a.scenario, "results": results}, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
