#!/usr/bin/python3
"""report.html of `ltsg report`: one self-contained page (plotly.js inlined, no network).

Usage: report_html.py DATA_DIR OUT_HTML [GOV[,GOV...]]
Reads DATA_DIR/report.json and DATA_DIR/<GOV>.csv (written by ltsg report) for each plotted
governor; with none (a campaign kept without trajectories), the page has the tables and the
distributions of every run's outcome. Units: km, s.
Needs Debian's python3-plotly (5.x) and python3-numpy; run with /usr/bin/python3.
"""
import html
import json
import math
import os
import sys

import numpy as np
import plotly.graph_objects as go
import plotly.io as pio
import plotly.offline
from plotly.subplots import make_subplots

COLORS = {"tsg": "#1f77b4", "ltsg": "#ff7f0e", "none": "#7f7f7f", "mpc": "#2ca02c"}
LABELS = {"tsg": "TSG (bisection)", "ltsg": "L-TSG (hybrid)", "none": "no governor",
          "mpc": "MPC (fuel-optimal peer)"}
# Points per run: the time histories keep every k-th; the 3-D view keeps every k-th of about
# THREE_D_POINTS and every point that brings the Deputy 7 % closer (the last metres resolved).
TIME_POINTS = 400
THREE_D_POINTS = 300
CLOSER = 0.93
# Views of the 3-D plot (half-width of the box around the Chief, km), also URL fragments:
# report.html#last-10m opens on that view.
VIEWS = [("whole", "whole approach", None), ("last-1km", "last 1 km", 1.0),
         ("last-100m", "last 100 m", 0.1), ("last-10m", "last 10 m", 0.01)]


def signif(a, digits=6):
    """Rounds to `digits` significant digits: a smaller page, no visible change."""
    a = np.asarray(a, dtype=float)
    out = a.copy()
    ok = np.isfinite(a) & (a != 0)
    mag = np.floor(np.log10(np.abs(a[ok])))
    scale = 10.0 ** (digits - 1 - mag)
    out[ok] = np.round(a[ok] * scale) / scale
    return out


def load(path):
    d = np.genfromtxt(path, delimiter=",", names=True)
    return np.atleast_1d(d)


def runs_of(d):
    return [(int(r), d[d["run"] == r]) for r in np.unique(d["run"])]


def status_of(meta, gov, run):
    for r in meta.get("runs", {}).get(gov, []):
        if r["run"] == run:
            return r["status"] or "?"
    return "?"


def cone_surface(cone_deg, approach, length):
    sign = -1.0 if approach == "-vbar" else 1.0
    ell = np.concatenate([np.geomspace(1e-6, 1.0, 24) * length])
    phi = np.linspace(0, 2 * np.pi, 48)
    L, P = np.meshgrid(np.concatenate([[0.0], ell]), phi)
    rad = L * math.tan(math.radians(cone_deg))
    return go.Surface(x=sign * L, y=rad * np.cos(P), z=rad * np.sin(P), opacity=0.18,
                      showscale=False, colorscale=[[0, "#2ca02c"], [1, "#2ca02c"]],
                      name="line-of-sight cone", hoverinfo="skip", showlegend=True)


def box(e, meta):
    """Axis ranges (km) of a view of half-length e: the approach side of V-bar and the cone's
    width across it, so the trajectories fill the view (aspect kept to scale)."""
    width = max(0.4, 1.15 * math.tan(math.radians(meta["cone_half_angle_deg"])))
    x = [-e, 0.1 * e] if meta["approach"] == "-vbar" else [-0.1 * e, e]
    return x, [-width * e, width * e], [-width * e, width * e]


def scene(e, meta):
    x, y, z = box(e, meta)
    return {"xaxis": {"range": x, "title": "V-bar (km)"},
            "yaxis": {"range": y, "title": "orbit normal (km)"},
            "zaxis": {"range": z, "title": "B (km)"},
            "aspectmode": "manual",
            "aspectratio": {"x": 1.1, "y": (y[1] - y[0]) / e, "z": (z[1] - z[0]) / e}}


def thin_3d(r):
    """Indices kept in the 3-D view: uniform, plus log-spaced in distance to the Chief."""
    step = max(1, len(r) // THREE_D_POINTS)
    keep = np.zeros(len(r), dtype=bool)
    keep[::step] = True
    keep[-1] = True
    last = math.inf
    for i, dist in enumerate(r["dist_chief_km"]):
        if dist < CLOSER * last or keep[i]:
            keep[i] = True
            last = dist
    return np.nonzero(keep)[0]


def figure_3d(data, meta):
    fig = go.Figure()
    extent = 0.0
    for g, d in data.items():
        for j, (k, r) in enumerate(runs_of(d)):
            extent = max(extent, float(np.nanmax(np.abs(np.c_[r["v_km"], r["n_km"], r["b_km"]]))))
            st = status_of(meta, g, k)
            r = r[thin_3d(r)]
            fig.add_trace(go.Scatter3d(
                x=signif(r["v_km"]), y=signif(r["n_km"]), z=signif(r["b_km"]), mode="lines",
                line={"color": COLORS.get(g, "black"), "width": 4},
                opacity=0.9, name=LABELS.get(g, g), legendgroup=g, showlegend=j == 0,
                hovertemplate=(f"<b>{html.escape(LABELS.get(g, g))}</b>, run {k} ({st})<br>"
                               "V %{x:.5g} km<br>N %{y:.5g} km<br>B %{z:.5g} km<extra></extra>")))
    extent = max(extent, 1e-3) * 1.05
    fig.add_trace(cone_surface(meta["cone_half_angle_deg"], meta["approach"], extent))
    fig.add_trace(go.Scatter3d(x=[0], y=[0], z=[0], mode="markers", name="Chief",
                               marker={"size": 4, "color": "black"},
                               hovertemplate="Chief (docking port)<extra></extra>"))
    buttons = [{"label": label, "method": "relayout",
                "args": [dict(zip(("scene.xaxis.range", "scene.yaxis.range", "scene.zaxis.range"),
                                  box(e or extent, meta)))]}
               for _, label, e in VIEWS if e is None or e < extent]
    fig.update_layout(
        title=f"{meta['scenario']}: relative trajectories in the Chief's VNB frame "
              f"({meta['approach']} approach, cone half-angle {meta['cone_half_angle_deg']:g} deg)",
        scene=scene(extent, meta), height=720, margin={"l": 0, "r": 0, "t": 60, "b": 0},
        legend={"x": 0.01, "y": 0.98},
        updatemenus=[{"type": "buttons", "direction": "right", "x": 0.5, "xanchor": "center",
                      "y": 1.0, "yanchor": "bottom", "buttons": buttons}])
    return fig


def dock_time(data):
    """Latest time at which t_back first reaches 0 over all runs (the active phase)."""
    latest = 0.0
    for d in data.values():
        for _, r in runs_of(d):
            zero = np.nonzero(r["t_back_s"] == 0.0)[0]
            latest = max(latest, r["t_s"][zero[0]] if len(zero) else r["t_s"][-1])
    return latest


def keep_extremes(y, step):
    """Indices of a time history kept for plotting: every step-th, the last, and in each bucket
    of `step` samples the smallest and the largest (NaN ignored), so that the plotted extremes
    are the flown ones (a constraint's worst value is never decimated away)."""
    n = len(y)
    keep = [np.arange(0, n, step), [n - 1]]
    if step > 1 and n > 0:
        pad = (-n) % step
        b = np.r_[np.asarray(y, dtype=float), np.full(pad, np.nan)].reshape(-1, step)
        valid = ~np.all(np.isnan(b), axis=1)
        rows = np.nonzero(valid)[0]
        base = rows * step
        keep += [base + np.nanargmin(b[valid], axis=1), base + np.nanargmax(b[valid], axis=1)]
    return np.unique(np.concatenate(keep).astype(int))


def figure_time(data, meta):
    panels = [("dist_chief_km", "distance to Chief (km)", True, 1.0),
              ("speed_chief_km_s", "speed rel. Chief (km/s)", True, 1.0),
              ("h1", "h1 cone (-)", False, 1.0),
              ("h2_km_s2", "h2 thrust (km/s^2)", False, 1.0),
              ("h3_km_s", "h3 docking (km/s)", False, 1.0),
              ("u_km_s2", "|u| (m/s^2)", False, 1e3),
              ("t_back_s", "t_back (s)", False, 1.0)]
    fig = make_subplots(rows=len(panels), cols=1, shared_xaxes=True, vertical_spacing=0.012)
    for g, d in data.items():
        for j, (k, r) in enumerate(runs_of(d)):
            st = status_of(meta, g, k)
            step = max(1, len(r) // TIME_POINTS)
            for p, (key, label, log, scale) in enumerate(panels):
                idx = keep_extremes(r[key], step)
                t = signif(r["t_s"][idx])
                y = signif(scale * r[key][idx])
                if log:
                    y = np.where(y > 0, y, np.nan)
                fig.add_trace(go.Scattergl(
                    x=t, y=y, mode="lines", line={"color": COLORS.get(g, "black"), "width": 1},
                    opacity=0.6, name=LABELS.get(g, g), legendgroup=g,
                    showlegend=(j == 0 and p == 0),
                    hovertemplate=(f"{html.escape(LABELS.get(g, g))}, run {k} ({st})<br>"
                                   f"t %{{x:.0f}} s<br>{html.escape(label)} %{{y:.4g}}"
                                   "<extra></extra>")), row=p + 1, col=1)
    for p, (key, label, log, _) in enumerate(panels):
        fig.update_yaxes(title_text=label, type="log" if log else "linear", row=p + 1, col=1,
                         title_font={"size": 10})
        if key in ("h1", "h2_km_s2", "h3_km_s"):
            fig.add_hline(y=0.0, line={"color": "red", "dash": "dash", "width": 1}, row=p + 1,
                          col=1)
    fig.update_xaxes(title_text="time (s)", row=len(panels), col=1)
    fig.update_xaxes(range=[0, 1.2 * dock_time(data) + 60.0])
    fig.update_layout(height=1500, title="Time histories (zoom one panel: every panel follows)",
                      hovermode="closest", margin={"t": 60})
    return fig


def table_html(meta):
    rows = meta["table"]
    paper = meta.get("paper")
    head = ("<tr><th>governor</th><th>runs</th><th>successes</th><th>violations</th>"
            "<th>mean update (ms)</th><th>worst update (ms)</th><th>mean delta-V (km/s)</th>"
            "<th>mean contact (s)</th><th>bisections avoided</th></tr>")
    body = ""

    def ms(x):
        return "-" if x is None else f"{x:.3f}"

    for r in rows:
        contact, avoided = r.get("mean_contact_time_s"), r.get("bisections_avoided")
        body += ("<tr><td>{}{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
                 "<td>{}</td><td>{:.4f}</td><td>{}</td><td>{}</td></tr>").format(
            html.escape(r["governor"]), " (ours)" if paper else "", r["runs"], r["successes"],
            r["violations"], ms(r["mean_update_ms"]), ms(r["worst_update_ms"]),
            r["mean_delta_v_km_s"],
            "-" if contact is None else f"{contact:.0f}",
            "-" if avoided is None else f"{100 * avoided:.1f} %")
    if paper:
        for p in paper:
            g, avoided = p["governor"], p.get("bisections_avoided")
            body += ("<tr class=paper><td>{} (paper)</td><td>100</td><td>100</td><td>0</td>"
                     "<td>{:.1f}</td><td>{:.1f}</td><td>{:.4f}</td><td>-</td><td>{}</td></tr>").format(
                "TSG" if g == "tsg" else "L-TSG", p["mean_update_ms"], p["worst_update_ms"],
                p["mean_delta_v_km_s"], f"{100 * avoided:.1f} %" if avoided else "0 %")
    out = f"<table>{head}{body}</table>"
    n = min((r["runs"] for r in rows), default=0)
    if paper and n < 100:
        out += (f"<p class=caveat>Only {n} run(s) here; the paper's Table 3 is over 100 "
                "dispersed runs. Means and worst cases of so few runs are not comparable with "
                "it.</p>")
    elif not paper:
        out += "<p>No published figures for this scenario (the paper flies leo and molniya).</p>"
    return out


def parameters_html(meta):
    rows = "".join(f"<tr><td>{html.escape(k)}</td><td class=text>{html.escape(v)}</td></tr>"
                   for k, v in meta.get("parameters", []))
    return f"<h2>Scenario</h2><table><tr><th>parameter</th><th class=text>value</th></tr>{rows}</table>"


def figure_outcomes(meta):
    """Distributions of every run's outcome (delta-V, contact time, worst update), kept
    trajectory or not."""
    panels = [("delta_v_km_s", "delta-V (km/s)"), ("contact_time_s", "contact time (s)"),
              ("update_time_max_ms", "worst update of a run (ms)")]
    fig = make_subplots(rows=1, cols=len(panels), subplot_titles=[p[1] for p in panels])
    for g, o in meta.get("outcomes", {}).items():
        for p, (key, _) in enumerate(panels):
            x = np.array([np.nan if v is None else v for v in o[key]], dtype=float)
            fig.add_trace(go.Histogram(x=x[np.isfinite(x)], name=LABELS.get(g, g),
                                       legendgroup=g, showlegend=p == 0, opacity=0.6,
                                       marker={"color": COLORS.get(g, "black")}),
                          row=1, col=p + 1)
    fig.update_layout(barmode="overlay", height=380, margin={"t": 60},
                      title="Every run's outcome")
    return fig


def spread_html(meta):
    if meta["kind"] != "campaign":
        return ""
    out = ("<h3>Spread over runs</h3><table><tr><th>governor</th>"
           "<th>success rate (Wilson 95 %)</th><th>delta-V p50 / p95 / p99 / max (km/s)</th>"
           "<th>update p50 / p95 / p99 / max, every update (ms)</th>"
           "<th>worst update of a run p50 / p95 / p99 / max (ms)</th></tr>")

    def pct(p, scale, fmt):
        if not p:
            return "-"
        return " / ".join(format(scale * p[k], fmt) for k in ("p50", "p95", "p99", "max"))

    for g, s in meta["summaries"].items():
        lo, hi = s.get("success_rate_wilson95", [0, 0])
        out += ("<tr><td>{}</td><td>{}/{} [{:.3f}, {:.3f}]</td><td>{}</td><td>{}</td>"
                "<td>{}</td></tr>").format(
            html.escape(g), s.get("successes", 0), s.get("runs", 0), lo, hi,
            pct(s.get("delta_v_km_s_percentiles"), 1, ".4f"),
            pct(s.get("update_time_s_percentiles"), 1e3, ".3f"),
            pct(s.get("update_time_max_s_percentiles"), 1e3, ".3f"))
    return out + "</table>"


STYLE = """
body { font-family: sans-serif; margin: 1.5em; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0; }
td, th { border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: right; }
td:first-child, th:first-child { text-align: left; }
td.text, th.text { text-align: left; }
tr.paper td { color: #555; font-style: italic; }
p.caveat { color: #a40; }
"""


def table_title(meta):
    return ("Table 3 (paper &sect;V.C): ours beside the paper's" if meta.get("paper_scenario")
            else "Results")


def times_note(meta):
    note = "Times are wall-clock per active governor update on this machine (single thread per run)"
    if meta.get("paper_scenario"):
        note += "; the paper's were measured on its own hardware with its own implementation"
    return note + "."


def page_head(meta):
    """The page's head (plotly.js inlined) and its title line."""
    title = f"ltsg report: {html.escape(meta['scenario'])} ({html.escape(meta['kind'])})"
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>{title}</title>
<style>{STYLE}</style>
<script type="text/javascript">{plotly.offline.get_plotlyjs()}</script>
</head><body>
<h1>{title}</h1>"""


def write_page(out_html, page):
    tmp = out_html + ".tmp.%d" % os.getpid()
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(page)
    os.replace(tmp, out_html)
    return 0


def write_summary_page(meta, out_html):
    """The page of a campaign kept without trajectories: tables, parameters, distributions."""
    config = {"displaylogo": False, "responsive": True}
    divo = pio.to_html(figure_outcomes(meta), include_plotlyjs=False, full_html=False,
                       config=config)
    retain = html.escape(meta.get("retain") or "summary")
    page = f"""{page_head(meta)}
<p>Source <code>{html.escape(meta['source'])}</code>, scenario hash
<code>{html.escape(meta['scenario_hash'][:16])}</code>. The campaign kept no trajectory
(--retain {retain}): tables and distributions only; fly it with --retain full for the 3-D view
and the time histories.</p>
<h2>{table_title(meta)}</h2>
{table_html(meta)}
{spread_html(meta)}
<p>{times_note(meta)}</p>
{parameters_html(meta)}
<h2>Distributions</h2>
<div id="outcomes">{divo}</div>
</body></html>
"""
    return write_page(out_html, page)


def main(argv):
    if len(argv) not in (3, 4):
        sys.stderr.write(__doc__)
        return 2
    data_dir, out_html = argv[1], argv[2]
    govs = [g for g in (argv[3] if len(argv) == 4 else "").split(",") if g]
    with open(os.path.join(data_dir, "report.json")) as f:
        meta = json.load(f)
    if not govs:
        return write_summary_page(meta, out_html)
    data = {g: load(os.path.join(data_dir, g + ".csv")) for g in govs}
    fig3 = figure_3d(data, meta)
    extent = fig3.layout.scene.xaxis.range[1] - fig3.layout.scene.xaxis.range[0]
    extent /= 1.1
    views = {key: box(e or extent, meta) for key, _, e in VIEWS}
    figt = figure_time(data, meta)
    config = {"displaylogo": False, "responsive": True}
    div3 = pio.to_html(fig3, include_plotlyjs=False, full_html=False, config=config)
    divt = pio.to_html(figt, include_plotlyjs=False, full_html=False, config=config)
    n_runs = {g: len(runs_of(d)) for g, d in data.items()}
    page = f"""{page_head(meta)}
<p>Source <code>{html.escape(meta['source'])}</code>, scenario hash
<code>{html.escape(meta['scenario_hash'][:16])}</code>; runs shown:
{", ".join(f"{html.escape(g)} {n}" for g, n in n_runs.items())}.</p>
<h2>Relative trajectories</h2>
<p>Drag to turn, scroll to zoom; the buttons frame the last kilometre, 100 m and 10 m (also as
links: <a href="#last-1km">#last-1km</a>, <a href="#last-10m">#last-10m</a>). Hover a curve for
its governor, run and outcome; click a legend entry to hide a governor.</p>
<div id="view3d">{div3}</div>
<h2>{table_title(meta)}</h2>
{table_html(meta)}
{spread_html(meta)}
<p>{times_note(meta)}</p>
{parameters_html(meta)}
<h2>Time histories</h2>
<div id="history">{divt}</div>
<script type="text/javascript">
(function () {{
  var views = {json.dumps(views)};
  function apply() {{
    var key = window.location.hash.replace("#", "");
    if (!(key in views)) return;
    var v = views[key];
    var div = document.querySelector("#view3d .plotly-graph-div");
    Plotly.relayout(div, {{"scene.xaxis.range": v[0], "scene.yaxis.range": v[1],
                          "scene.zaxis.range": v[2]}});
  }}
  window.addEventListener("hashchange", apply);
  apply();
}})();
</script>
</body></html>
"""
    return write_page(out_html, page)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
