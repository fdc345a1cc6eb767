#!/usr/bin/python3
"""results.h5 and report.html as a user meets them (docs/results.md, docs/report.md).

A 2-run LEO campaign (tsg, ltsg, --retain full): `ltsg inspect` validates results.h5, h5py reads
it without help, `ltsg report` writes a self-contained report.html, and headless Chromium opens
it with no console errors and draws the 3-D view (whole approach and #last-10m).

Usage: report_browser_test.py LTSG_CLI WORK_DIR. Exit 77 (skipped) when Chromium is missing,
unless CI is set (CI installs it: scripts/install-deps.sh).
"""
import json
import os
import re
import shutil
import subprocess
import sys

import h5py
import matplotlib.image
import numpy as np

CLI, WORK = sys.argv[1], sys.argv[2]
SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def run(args, **kw):
    p = subprocess.run(args, capture_output=True, text=True, **kw)
    if p.returncode != 0:
        print(p.stdout, p.stderr)
    return p


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
out = os.path.join(WORK, "campaign")
p = run([CLI, "campaign", os.path.join(SOURCE, "scenarios", "leo.toml"), "--runs", "2",
         "--governor", "tsg,ltsg", "--retain", "full", "--out", out, "--quiet", "--jobs", "2"])
check(p.returncode == 0, "campaign --retain full exits 0")
check(not any(f.endswith(".bin") for _, _, fs in os.walk(out) for f in fs),
      "staged trajectories removed once results.h5 holds them")

# ---- results.h5 ----
p = run([CLI, "inspect", os.path.join(out, "results.h5")])
check(p.returncode == 0 and "every kept trajectory's SHA-256 matches" in p.stdout,
      "ltsg inspect validates results.h5")
with h5py.File(os.path.join(out, "results.h5"), "r") as f:
    check(f.attrs["format"] == b"ltsg-results", "root attribute format")
    runs = f["runs"][:]
    check(len(runs) == 4, "4 rows (2 runs x 2 governors)")
    govs = [g.decode() for g in runs["governor"]]
    check(govs == ["tsg", "ltsg", "tsg", "ltsg"], "rows ordered by run, then governor")
    for name in ("violations", "accepted_predictions", "certified_predictions",
                 "delta_v_km_s", "trajectory_sha256"):
        check(name in runs.dtype.names, f"runs table has {name}")
    tr = f["trajectories"]
    for name, ds in tr.items():
        check("units" in ds.attrs and "frame" in ds.attrs, f"{name} has units and frame")
    off, n = runs["trajectory_offset"], runs["trajectory_rows"]
    check(bool(np.all(off[1:] == off[:-1] + n[:-1])) and off[0] == 0, "offsets contiguous")
    i0, i1 = int(off[1]), int(off[1] + n[1])
    chief, deputy = tr["chief_eci"][i0:i1], tr["deputy_eci"][i0:i1]
    rel = tr["rel_position_vnb_km"][i0:i1]
    dist = np.linalg.norm(deputy[:, :3] - chief[:, :3], axis=1)
    check(np.allclose(np.linalg.norm(rel, axis=1), dist, rtol=1e-12, atol=1e-12),
          "|rel_position_vnb_km| equals the ECI distance")
    # VNB x axis is along the Chief's velocity: check one row against the definition.
    k = len(chief) // 2
    r_c, v_c = chief[k, :3], chief[k, 3:]
    x = v_c / np.linalg.norm(v_c)
    y = np.cross(r_c, x)
    y /= np.linalg.norm(y)
    check(abs(np.dot(deputy[k, :3] - r_c, x) - rel[k, 0]) < 1e-9, "VNB x along the velocity")
    check(abs(np.dot(deputy[k, :3] - r_c, y) - rel[k, 1]) < 1e-9, "VNB y along r x v")
    check(runs["success"].all(), "every run docked")

# ---- report.html ----
p = run([CLI, "report", out])
check(p.returncode == 0, "ltsg report exits 0")
html_path = os.path.join(out, "report.html")
page = open(html_path, encoding="utf-8").read()
check(len(page) > 3_000_000, "plotly.js is inlined (page > 3 MB)")
check(re.search(r"<script[^>]*\ssrc=", page) is None, "no external script")
# Outside the inlined library (whose comments cite web pages), nothing refers to the network.
own = re.sub(r"<script[^>]*>.*?</script>", "", page, flags=re.S)
check(re.search(r"(href|src)=\"(https?:)?//", own) is None, "no network reference in the page")
check("Only 2 run(s) here" in page, "caveat when fewer than 100 runs")
check("Wilson" in page and "p95" in page, "Table 3 with spread (Wilson, percentiles)")

# The plotted extremes are the flown ones: the time-history figure the page draws, rebuilt by
# the script's own functions from the data it read, has per run the worst (largest) and best h1,
# h2 and h3 of results.h5, to the 6 significant digits the page keeps (signif).
sys.path.insert(0, os.path.join(SOURCE, "scripts"))
import report_html  # noqa: E402

data_dir = os.path.join(out, "figures", "data")
meta = json.load(open(os.path.join(data_dir, "report.json")))
data = {g: report_html.load(os.path.join(data_dir, g + ".csv")) for g in ("tsg", "ltsg")}
fig = report_html.figure_time(data, meta)
panels = {"y3": "h1", "y4": "h2_km_s2", "y5": "h3_km_s"}
with h5py.File(os.path.join(out, "results.h5"), "r") as f:
    runs = f["runs"][:]
    tr = f["trajectories"]
    for row, (g, k) in enumerate(zip([x.decode() for x in runs["governor"]], runs["run_index"])):
        i0, i1 = int(runs["trajectory_offset"][row]), int(runs["trajectory_offset"][row]
                                                         + runs["trajectory_rows"][row])
        traces = [t for t in fig.data if t.legendgroup == g and f"run {k} " in t.hovertemplate]
        for axis, key in panels.items():
            flown = tr[key][i0:i1]
            plotted = np.concatenate([np.asarray(t.y, dtype=float) for t in traces
                                      if (t.yaxis or "y") == axis])
            ok = (report_html.signif(np.nanmax(flown)) == np.nanmax(plotted)
                  and report_html.signif(np.nanmin(flown)) == np.nanmin(plotted))
            check(ok, f"run {k} {g}: plotted {key} extremes {np.nanmin(plotted):.6g} .. "
                      f"{np.nanmax(plotted):.6g} are the flown {np.nanmin(flown):.6g} .. "
                      f"{np.nanmax(flown):.6g}")

chromium = shutil.which("chromium") or shutil.which("chromium-browser")
if chromium is None:
    if os.environ.get("CI"):
        check(False, "chromium is installed (scripts/install-deps.sh)")
    else:
        print("SKIP browser part: no chromium (Debian package chromium)")
        sys.exit(1 if failures else 77)
if chromium is not None:
    # Known notices of a software GL renderer, not errors of the page.
    benign = re.compile(r"GL Driver Message|willReadFrequently|GPU stall")

    def shoot(fragment, png):
        args = [chromium, "--headless=new", "--no-sandbox", "--disable-gpu",
                "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
                "--no-first-run", "--disable-extensions", "--enable-logging=stderr", "--v=0",
                f"--user-data-dir={os.path.join(WORK, 'chrome-profile')}",
                "--window-size=1400,1000", "--virtual-time-budget=10000",
                f"--screenshot={png}", "file://" + html_path + fragment]
        q = subprocess.run(args, capture_output=True, text=True, timeout=180)
        console = [ln for ln in q.stderr.splitlines() if ":CONSOLE" in ln]
        errors = [ln for ln in console if not benign.search(ln)]
        for ln in errors:
            print("console:", ln)
        check(q.returncode == 0 and os.path.exists(png), f"chromium screenshot {fragment or '/'}")
        check(not errors, f"no console errors {fragment or '/'}")
        img = matplotlib.image.imread(png)[:, :, :3]
        # The 3-D view is the first plot of the page: rows 250..950 of the 1400x1000 window.
        area = img[250:950, :, :]
        # Saturated pixels by hue: TSG blue (#1f77b4), L-TSG orange (#ff7f0e), the green cone.
        r, g, b = area[:, :, 0], area[:, :, 1], area[:, :, 2]
        saturated = area.max(axis=2) - area.min(axis=2) > 0.25
        blue = (saturated & (b > r + 0.2) & (b > g)).sum()
        orange = (saturated & (r > b + 0.3) & (r > g)).sum()
        green = ((g > r + 0.05) & (g > b)).sum()
        background = np.all(area > 0.88, axis=2).sum()
        print(f"     {fragment or '/'}: blue {blue}, orange {orange}, cone-green {green}, "
              f"light background {background} of {area.shape[0] * area.shape[1]} pixels")
        check(blue > 100 and orange > 100, f"trajectories drawn in the 3-D view {fragment}")
        check(green > 2000, f"cone drawn in the 3-D view {fragment}")

    shoot("", os.path.join(WORK, "report.png"))
    shoot("#last-10m", os.path.join(WORK, "report-last-10m.png"))

print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
