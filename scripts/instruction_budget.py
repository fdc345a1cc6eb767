#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Instructions per governor update on every flight target, counted by qemu-user.

Builds the flight project (flight/CMakeLists.txt) for x86-64, aarch64 and armhf, exports the
governor files of LEO and Molniya (TSG and L-TSG, portable inference), flies each file's
reference mission with examples/c/count_update.c under qemu with bench/qemu_insn_plugin.c, and
fits instructions = a * (prediction steps + extension steps) + b per update. Guest instructions
are counted, so the figures do not depend on the machine that runs them.
Writes a Markdown table (docs/performance.md, "Instructions per update") and a JSON file.

  scripts/instruction_budget.py --ltsg build/apps/ltsg/ltsg --work /tmp/insn --out bench/results/insn.json
"""
import argparse
import json
import os
import shutil
import subprocess
import sys

TARGETS = [  # name, toolchain file (None: native), qemu
    ("x86-64", None, "qemu-x86_64"),
    ("aarch64", "aarch64-linux-gnu.cmake", "qemu-aarch64"),
    ("armhf", "arm-linux-gnueabihf.cmake", "qemu-arm"),
]
CASES = [("leo", "tsg"), ("leo", "ltsg"), ("molniya", "tsg"), ("molniya", "ltsg")]


def run(cmd, **kw):
    r = subprocess.run(cmd, check=False, text=True, capture_output=True, **kw)
    if r.returncode != 0:
        sys.exit(f"failed ({r.returncode}): {' '.join(cmd)}\n{r.stdout}\n{r.stderr}")
    return r.stdout


def fit(rows):
    """Least squares insns = a * steps + b over the updates (initial search excluded)."""
    xs = [r["steps"] + r["extension_steps"] for r in rows]
    ys = [r["insns"] for r in rows]
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    a = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else 0.0
    return a, my - a * mx


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    p.add_argument("--ltsg", default=os.path.join(root, "build/apps/ltsg/ltsg"))
    p.add_argument("--work", default="/tmp/ltsg-insn")
    p.add_argument("--out", default=None, help="JSON file of every figure")
    p.add_argument("--targets", default="x86-64,aarch64,armhf")
    args = p.parse_args()
    os.makedirs(args.work, exist_ok=True)
    plugin = os.path.join(args.work, "libqemu_insn_plugin.so")
    run(["gcc", "-shared", "-fPIC", "-O2", "-o", plugin, os.path.join(root, "bench/qemu_insn_plugin.c")])
    files = {}
    for sc, gov in CASES:
        f = os.path.join(args.work, f"{sc}-{gov}.bin")
        run([args.ltsg, "export-governor", os.path.join(root, "scenarios", f"{sc}.toml"), "--governor", gov,
             "--inference-isa", "portable", "--out", f, "--quiet"])
        files[(sc, gov)] = f
    launcher = ["-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"] if shutil.which("ccache") else []
    results = []
    for name, toolchain, qemu in TARGETS:
        if name not in args.targets.split(","):
            continue
        b = os.path.join(args.work, "build-" + name)
        cfg = ["cmake", "-S", os.path.join(root, "flight"), "-B", b] + launcher
        if toolchain:
            cfg.append("-DCMAKE_TOOLCHAIN_FILE=" + os.path.join(root, "cmake/toolchains", toolchain))
        else:
            cfg.append("-DCMAKE_EXE_LINKER_FLAGS=-static")
        run(cfg)
        run(["cmake", "--build", b, "--parallel", "2", "--target", "count_update"])
        for (sc, gov), f in files.items():
            counts_file = os.path.join(args.work, f"{name}-{sc}-{gov}.counts")
            out = run([qemu, "-plugin", f"{plugin},out={counts_file}", os.path.join(b, "count_update"), f])
            rows = [dict(zip(["call", "step", "predictions", "steps", "extension_steps"], l.split(",")))
                    for l in out.strip().splitlines()[1:]]
            counts = [int(l) for l in open(counts_file) if not l.startswith("#")]
            assert len(counts) == len(rows), (len(counts), len(rows))
            for r, c in zip(rows, counts):
                for k in ("step", "predictions", "steps", "extension_steps"):
                    r[k] = int(r[k])
                r["insns"] = c
            updates = [r for r in rows if r["call"] == "update"]
            a, b0 = fit(updates)
            worst = max(updates, key=lambda r: r["insns"])
            results.append({
                "target": name, "scenario": sc, "governor": gov, "updates": len(updates),
                "insns_per_step": a, "insns_per_update_fixed": b0,
                "initial_insns": rows[0]["insns"], "initial_steps": rows[0]["steps"],
                "worst_update_insns": worst["insns"],
                "worst_update_steps": worst["steps"] + worst["extension_steps"],
                "worst_update_step": worst["step"],
                "mean_update_insns": sum(r["insns"] for r in updates) / len(updates),
            })
            print(f"{name} {sc} {gov}: {a:.0f} insns/step, worst update {worst['insns']:,} insns "
                  f"({worst['steps'] + worst['extension_steps']} steps)", flush=True)
    print("\n| target | orbit | governor | instructions per step | worst update: steps | worst update: instructions | mean update | initial search |")
    print("|---|---|---|---|---|---|---|---|")
    for r in results:
        print(f"| {r['target']} | {r['scenario']} | {r['governor']} | {r['insns_per_step']:.0f} | "
              f"{r['worst_update_steps']:,} | {r['worst_update_insns']:,} | {r['mean_update_insns']:,.0f} | "
              f"{r['initial_insns']:,} ({r['initial_steps']:,} steps) |")
    if args.out:
        os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
        with open(args.out, "w") as f:
            json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
