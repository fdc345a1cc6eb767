#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The library's governor flying a plant written in Python (docs/python.md, "Your own plant").

The plant integrates the true Chief and Deputy under two-body gravity plus J2 (both), with a
small differential drag on the Deputy; the governor and the LQR know only their Keplerian
model. Each step the governor sees the measured relative state X_d - X_c placed on its own
Chief (X_c model + relative), as the fault plant of the C++ library does in its simplest form
(docs/robustness.md). Prints the outcome; --plot writes own_plant.png.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/own_plant.py scenarios/leo.toml
"""
import argparse
import sys

import numpy as np

import ltsg

J2 = 1.08262668e-3
R_EARTH_KM = 6378.137


def acceleration(x, mu, drag_km_s2):
    """Two-body + J2 (km/s^2) and, along -v, a constant drag magnitude."""
    r = x[:3]
    rn = np.linalg.norm(r)
    a = -mu * r / rn**3
    z2 = (r[2] / rn) ** 2
    k = 1.5 * J2 * mu * R_EARTH_KM**2 / rn**5
    a = a + k * np.array([r[0] * (5 * z2 - 1), r[1] * (5 * z2 - 1), r[2] * (5 * z2 - 3)])
    if drag_km_s2:
        v = x[3:]
        a = a - drag_km_s2 * v / np.linalg.norm(v)
    return a


def rk4(x, u, dt, mu, drag_km_s2=0.0):
    def f(s):
        return np.concatenate((s[3:], acceleration(s, mu, drag_km_s2) + u))
    k1 = f(x)
    k2 = f(x + 0.5 * dt * k1)
    k3 = f(x + 0.5 * dt * k2)
    k4 = f(x + dt * k3)
    return x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


def fly(scenario, kind="tsg", drag_km_s2=1e-9, periods=2.0):
    g = ltsg.Governor(scenario, kind)
    dt, mu, every = g.dt_s, g.mu_km3_s2, g.update_every_steps
    chief = g.chief(0)                        # the true Chief starts on the model's orbit
    deputy = scenario.deputy_start()          # the scenario's nominal Deputy start
    start = g.initialize(0, deputy)
    if not start["feasible"]:
        raise SystemExit(f"no feasible initial shift: {start['message']}")
    steps = int(np.ceil(periods * g.period_s / dt))
    hist = {"t_s": [], "rel": [], "t_back_s": [], "u": [], "h1": []}
    unverified, violations, dv = 0, 0, 0.0
    for k in range(steps):
        seen = g.chief(k) + (deputy - chief)  # the relative state on the model's Chief
        if k > 0 and k % every == 0 and not g.finished:
            unverified += g.update(k, seen)["unverified"]
        u = g.control(k, seen)
        h1, _, h3 = g.constraints(k, seen, u)
        violations += (h1 > 0) or (h3 > 0)
        hist["t_s"].append(k * dt)
        hist["rel"].append(deputy - chief)
        hist["t_back_s"].append(g.t_back_s)
        hist["u"].append(u)
        hist["h1"].append(h1)
        dv += np.linalg.norm(u) * dt
        chief = rk4(chief, np.zeros(3), dt, mu)
        deputy = rk4(deputy, u, dt, mu, drag_km_s2)
    hist = {k: np.array(v) for k, v in hist.items()}
    final = deputy - chief
    return {
        "governor": kind,
        "final_distance_km": float(np.linalg.norm(final[:3])),
        "final_speed_km_s": float(np.linalg.norm(final[3:])),
        "violations": int(violations),
        "unverified_updates": int(unverified),
        "delta_v_km_s": dv,
        "dock_time_s": float(hist["t_s"][np.argmax(hist["t_back_s"] == 0.0)])
        if np.any(hist["t_back_s"] == 0.0) else None,
    }, hist


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenario")
    p.add_argument("--governor", default="tsg", choices=["tsg", "ltsg", "none"])
    p.add_argument("--drag", type=float, default=1e-9, help="Deputy drag, km/s^2")
    p.add_argument("--periods", type=float, default=2.0)
    p.add_argument("--plot", action="store_true")
    a = p.parse_args(argv)
    result, hist = fly(ltsg.load_scenario(a.scenario), a.governor, a.drag, a.periods)
    for k, v in result.items():
        print(f"{k:20} {v}")
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
        ax[0].semilogy(hist["t_s"], np.linalg.norm(hist["rel"][:, :3], axis=1))
        ax[0].set_ylabel("|p_rel| (km)")
        ax[1].plot(hist["t_s"], hist["t_back_s"])
        ax[1].set_ylabel("t_back (s)")
        ax[1].set_xlabel("t (s)")
        fig.savefig("own_plant.png", dpi=120)
    return 0 if result["final_distance_km"] < 1e-3 and result["violations"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
