#!/usr/bin/python3
"""Figures of `ltsg report` (paper figures 6 to 13) from the reduced plot data.

Usage: report_figures.py DATA_DIR FIG_DIR SCENARIO CONE_HALF_ANGLE_DEG APPROACH GOV [GOV...]
Reads DATA_DIR/<GOV>.csv (written by ltsg report) and writes FIG_DIR/*.png. Units: km, s.
Run with Debian's /usr/bin/python3 (python3-matplotlib, python3-numpy), MPLBACKEND=Agg.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLORS = {"tsg": "tab:blue", "ltsg": "tab:orange", "none": "tab:gray", "mpc": "tab:green"}
LABELS = {"tsg": "TSG (bisection)", "ltsg": "L-TSG (hybrid)", "none": "no governor",
          "mpc": "MPC (fuel-optimal peer)"}


def load(path):
    d = np.genfromtxt(path, delimiter=",", names=True)
    return np.atleast_1d(d)


def runs_of(d):
    return [d[d["run"] == r] for r in np.unique(d["run"])]


def mean_on_grid(runs, key, t_grid):
    vals = []
    for r in runs:
        y = r[key]
        ok = np.isfinite(y)
        if ok.sum() < 2:
            continue
        vals.append(np.interp(t_grid, r["t_s"][ok], y[ok], right=np.nan))
    return np.nanmean(np.array(vals), axis=0) if vals else np.full_like(t_grid, np.nan)


def fig_trajectories(data, fig_dir, cone_deg, approach, scenario):
    fig = plt.figure(figsize=(6.5 * len(data), 6))
    for i, (g, d) in enumerate(data.items()):
        ax = fig.add_subplot(1, len(data), i + 1, projection="3d")
        runs = runs_of(d)
        extent = max(np.nanmax(np.abs(r["v_km"])) for r in runs)
        for j, r in enumerate(runs):
            ax.plot(r["v_km"], r["n_km"], r["b_km"], lw=0.6 if len(runs) > 1 else 1.5,
                    color=COLORS.get(g, "k"), alpha=0.35 if len(runs) > 1 else 1.0)
        # LoS cone: apex at the Chief, axis along -V-bar (or +V-bar), half-angle cone_deg.
        sign = -1.0 if approach == "-vbar" else 1.0
        length = np.linspace(0, extent, 12)
        phi = np.linspace(0, 2 * np.pi, 40)
        L, P = np.meshgrid(length, phi)
        rad = L * np.tan(np.radians(cone_deg))
        ax.plot_surface(sign * L, rad * np.cos(P), rad * np.sin(P), color="tab:green", alpha=0.12,
                        linewidth=0)
        ax.scatter([0], [0], [0], color="k", s=20, label="Chief")
        ax.set_xlabel("V-bar (km)")
        ax.set_ylabel("orbit normal (km)")
        ax.set_zlabel("B (km)")
        ax.set_title(f"{scenario}: {LABELS.get(g, g)}, {len(runs)} run(s)")
        ax.legend(loc="upper left")
    fig.tight_layout()
    fig.savefig(os.path.join(fig_dir, "trajectories_vnb.png"), dpi=130)
    plt.close(fig)


def dock_time(data):
    """Latest time at which t_back first reaches 0 over all runs (the active phase)."""
    latest = 0.0
    for d in data.values():
        for r in runs_of(d):
            zero = np.nonzero(r["t_back_s"] == 0.0)[0]
            latest = max(latest, r["t_s"][zero[0]] if len(zero) else r["t_s"][-1])
    return latest


def x_limit(data):
    return 1.2 * dock_time(data) + 60.0


def style(n_runs):
    return (1.2, 1.0) if n_runs == 1 else (0.5, 0.35)


def time_grid(data):
    return np.linspace(0.0, x_limit(data), 1500)


def fig_relative(data, fig_dir, scenario):
    t = time_grid(data)
    fig, axes = plt.subplots(2, 2, figsize=(12, 8), sharex=True)
    panels = [("dist_chief_km", "|p_d - p_c| (km)", "to the Chief"),
              ("speed_chief_km_s", "|v_d - v_c| (km/s)", "to the Chief"),
              ("dist_target_km", "|p_d - p_v| (km)", "to the virtual target"),
              ("speed_target_km_s", "|v_d - v_v| (km/s)", "to the virtual target")]
    for ax, (key, ylabel, what) in zip(axes.flat, panels):
        for g, d in data.items():
            ax.semilogy(t, np.maximum(mean_on_grid(runs_of(d), key, t), 1e-12),
                        color=COLORS.get(g, "k"), label=LABELS.get(g, g))
        ax.set_ylabel(ylabel)
        ax.set_xlim(0, x_limit(data))
        ax.set_title(f"mean relative {'position' if 'dist' in key else 'velocity'} {what}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    fig.suptitle(f"{scenario}: mean over runs")
    fig.tight_layout()
    fig.savefig(os.path.join(fig_dir, "relative_state.png"), dpi=130)
    plt.close(fig)


def fig_constraints(data, fig_dir, scenario):
    fig, axes = plt.subplots(3, 1, figsize=(11, 10), sharex=True)
    panels = [("h1", "h1 (LoS cone, -)"), ("h2_km_s2", "h2 (thrust, km/s^2)"),
              ("h3_km_s", "h3 (soft docking, km/s)")]
    for ax, (key, ylabel) in zip(axes, panels):
        for g, d in data.items():
            runs = runs_of(d)
            lw, alpha = style(len(runs))
            for j, r in enumerate(runs):
                ax.plot(r["t_s"], r[key], color=COLORS.get(g, "k"), lw=lw, alpha=alpha,
                        label=LABELS.get(g, g) if j == 0 else None)
        ax.set_xlim(0, x_limit(data))
        ax.axhline(0.0, color="r", ls="--", lw=1, label="bound (h <= 0)")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="lower right")
    axes[-1].set_xlabel("time (s)")
    axes[0].set_title(f"{scenario}: constraint values of every run (feasible when <= 0)")
    fig.tight_layout()
    fig.savefig(os.path.join(fig_dir, "constraints.png"), dpi=130)
    plt.close(fig)


def fig_control(data, fig_dir, scenario):
    fig, axes = plt.subplots(2, 1, figsize=(11, 7.5), sharex=True)
    for g, d in data.items():
        runs = runs_of(d)
        lw, alpha = style(len(runs))
        for j, r in enumerate(runs):
            lab = LABELS.get(g, g) if j == 0 else None
            axes[0].plot(r["t_s"], 1e3 * r["u_km_s2"], color=COLORS.get(g, "k"), lw=lw,
                         alpha=alpha, label=lab)
            axes[1].plot(r["t_s"], r["t_back_s"], color=COLORS.get(g, "k"), lw=lw, alpha=alpha,
                         label=lab)
    axes[1].set_xlim(0, x_limit(data))
    axes[0].set_ylabel("|u| (m/s^2)")
    axes[0].set_title(f"{scenario}: control magnitude")
    axes[1].set_ylabel("t_back (s)")
    axes[1].set_title("time shift")
    axes[1].set_xlabel("time (s)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best")  # t_back falls to 0 from above on +V-bar
    fig.tight_layout()
    fig.savefig(os.path.join(fig_dir, "control_and_time_shift.png"), dpi=130)
    plt.close(fig)


def main(argv):
    if len(argv) < 7:
        sys.stderr.write(__doc__)
        return 2
    data_dir, fig_dir, scenario, cone, approach = argv[1:6]
    govs = argv[6:]
    data = {g: load(os.path.join(data_dir, g + ".csv")) for g in govs}
    os.makedirs(fig_dir, exist_ok=True)
    fig_trajectories(data, fig_dir, float(cone), approach, scenario)
    fig_relative(data, fig_dir, scenario)
    fig_constraints(data, fig_dir, scenario)
    fig_control(data, fig_dir, scenario)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
