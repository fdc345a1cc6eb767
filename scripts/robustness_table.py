#!/usr/bin/python3
"""Markdown table of the fault campaigns under a directory (scripts/robustness.sh)."""
import json
import pathlib
import sys


def fmt(x, spec):
    return "n/a" if x is None else format(x, spec)


def main(root):
    rows = []
    for summary in sorted(pathlib.Path(root).glob("*/summary.json")):
        s = json.loads(summary.read_text())
        for gov, g in s["governors"].items():
            h1, h3 = g.get("max_h1"), g.get("max_h3_km_s")
            rows.append(
                f"| {summary.parent.name} | {gov} | {g['runs']} | {100 * g['success_rate']:.0f} % "
                f"| {g['violations_total']} | {fmt(None if h1 is None else -h1, '.2e')} "
                f"| {fmt(None if h3 is None else -1e3 * h3, '.1f')} "
                f"| {100 * g['fallback_rate']:.1f} % | {g['delta_v_mean_km_s']:.3f} "
                f"| {1e3 * g['update_time_mean_s']:.3f} |")
    print("| campaign | governor | runs | success | violating steps | min h1 margin "
          "| min h3 margin (m/s) | fallback rate | mean delta-V (km/s) | mean update (ms) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    print("\n".join(rows))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/robustness")
