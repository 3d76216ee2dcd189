#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Hopper edge radius study: the answers of feed runs made with different barrel.hopper_edge_radius, side by
side (validation/report/hopper_edge.md has the commands, the machine and the caveats).

For each run folder: throughput, drive power and torque over the measuring window with the standard error of
their mean (batch means: the window's 1 ms samples cut into 10 consecutive batches), the large overlaps the
DEM counts (contact-steps above 30 % of the radius, the largest fraction), the ledger residual, and from the
frames (snapshots, every output.frame_interval) the granules overlapping the hopper edge: the sharp rim (the
four rim lines) or the fillet (distance to its centre curve K minus r, docs/screw-geometry.md#rounded-hopper-
edge; K sampled every 1 um on the corner curves), counted where the granule centre lies in the widened window,
as the geometry's dispatch does.

With --from T the throughput, torque and power are taken over [T, end] instead of the run's measuring
window: throughput from outlet_granules.csv (mass of the granules that left in it over its length), torque
from timeseries/torque_Nm (for a run extended by --restart, whose window still starts at measure_after).

Usage: /usr/bin/python3 validation/hopper_edge/analyse.py [--from T] LABEL=RUN_DIR [LABEL=RUN_DIR ...]
Prints one Markdown table row per run (the page's tables are made from it).
"""
import csv
import json
import math
import sys

import h5py
import numpy as np
import yaml


def si_length(text):
    v, u = str(text).split()
    return float(v) * {"mm": 1e-3, "m": 1.0, "um": 1e-6}[u]


def si_angle(text):
    v, u = str(text).split()
    return float(v) * (math.pi / 180.0 if u == "deg" else 1.0)


def edge_overlaps(case, f, t_from):
    """Largest overlap / radius with the hopper edge over the frames at t >= t_from, and the number of
    (frame, granule) contacts with it, all and at the downstream end (z > z_end - radius)."""
    D = si_length(case["screw"]["diameter"])
    Rb = 0.5 * D + si_length(case["screw"]["flight_clearance"])
    alpha = 0.5 * si_angle(case["barrel"]["hopper_opening_angle"])
    L = si_length(case["barrel"]["hopper_opening_length"])
    r = si_length(case["barrel"].get("hopper_edge_radius", "0 mm"))
    a, R = Rb * math.sin(alpha), Rb + r
    cy = math.sqrt(R * R - (a + r) ** 2)
    phi = np.linspace(0.0, 0.5 * math.pi, max(2, int(0.5 * math.pi * r / 1e-6)))
    xc = a + r * np.cos(phi)
    corner = np.stack([xc, np.sqrt(R * R - xc * xc), L + r * np.sin(phi)], axis=1)
    times = f["frame_index/time"][:]
    idx = f["frame_index/index"][:]
    worst, n_all, n_down = 0.0, 0, 0
    for t, k in zip(times, idx):
        if t < t_from - 1e-9:
            continue
        g = f[f"frames/{int(k):06d}/spheres"]
        p, rad = g["position"][:], g["radius"][:]
        x, y, z = np.abs(p[:, 0]), p[:, 1], p[:, 2]
        rho = np.hypot(x, y)
        ok = (y > 0) & (rho > 0)
        if r == 0.0:  # the sharp rim: the window itself
            zone = ok & (np.abs(np.arctan2(x, y)) <= alpha) & (z >= 0) & (z <= L)
        else:
            dx = np.maximum(R * x / np.where(ok, rho, 1) - a, 0)
            du = np.maximum(z - L, 0)
            zone = ok & (z >= 0) & (dx * dx + du * du < r * r)
        if not zone.any():
            continue
        q = np.stack([x, y, z], axis=1)[zone]
        rq = rad[zone]
        rhoq = rho[zone]
        # axial line (a + r, C_y, z), z in [0, L]
        d2 = (q[:, 0] - (a + r)) ** 2 + (q[:, 1] - cy) ** 2 + (q[:, 2] - np.clip(q[:, 2], 0, L)) ** 2
        # arcs at z = L + r and z = 0 (- r), over |x| <= a (the sharp rim has the arc at z = 0 too)
        ex, ey = R * q[:, 0] / rhoq, R * q[:, 1] / rhoq
        on_arc = ex <= a
        for ze in ([L + r] if r > 0 else [L, 0.0]):
            da = (q[:, 0] - ex) ** 2 + (q[:, 1] - ey) ** 2 + (q[:, 2] - ze) ** 2
            d2 = np.where(on_arc, np.minimum(d2, da), d2)
        if r > 0:
            dc = ((q[:, None, :] - corner[None, :, :]) ** 2).sum(axis=2).min(axis=1)
            d2 = np.minimum(d2, dc)
        over = (rq - (np.sqrt(d2) - r)) / rq
        touching = over > 0
        n_all += int(touching.sum())
        n_down += int((touching & (q[:, 2] > L - rq)).sum())
        if touching.any():
            worst = max(worst, float(over[touching].max()))
    return worst, n_all, n_down


def batch_se(v, n=10):
    b = np.array([c.mean() for c in np.array_split(v, n)])
    return float(b.std(ddof=1) / math.sqrt(n))


def main():
    print("| run | r_e mm | throughput kg/h (+- se) | drive W (+- se) | torque N m (+- se) | J/g | "
          "contact-steps > 30 % | largest overlap % | edge contacts in frames (downstream) | largest edge overlap % "
          "| ledger residual | wall s | particle-steps/s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    args = sys.argv[1:]
    t_late = None
    if args and args[0] == "--from":
        t_late, args = float(args[1]), args[2:]
    for arg in args:
        label, d = arg.split("=", 1)
        s = json.load(open(f"{d}/summary.json"))
        f = h5py.File(f"{d}/run.h5", "r")
        case = yaml.safe_load(f["meta"].attrs["case_yaml"])
        ts = f["timeseries"]
        meas = ts["measuring"][:] > 0.5
        tq = ts["torque_Nm"][:][meas]
        omega = s["drive_power_from_torque_W"] / s["torque_Nm"]
        fs = s["feed_section"]
        # throughput's se from the summary's halves: the difference's se / 2 is the mean's se for two halves
        thr_se = fs["throughput_stationarity_kg_per_h"]["difference_std_error"] / 2.0
        thr, power, torque, jg = s["throughput_kg_per_h"], s["drive_power_W"], s["torque_Nm"], None
        if t_late is not None:
            t = ts["time"][:]
            late = t >= t_late - 1e-9
            tq = ts["torque_Nm"][:][late]
            span = t[-1] - t_late
            rows = list(csv.DictReader(open(f"{d}/outlet_granules.csv")))
            m = np.array([float(r["mass_kg"]) for r in rows if float(r["time_s"]) >= t_late])
            thr = m.sum() / span * 3600.0
            # Poisson count of leaving granules: se of the mass rate ~ sqrt(n) * mean mass / span
            thr_se = math.sqrt(len(m)) * (m.mean() if len(m) else 0.0) / span * 3600.0
            torque, power = float(tq.mean()), float(tq.mean()) * omega
            jg = power / (thr / 3.6) if thr > 0 else float("nan")
        if jg is None:
            jg = s.get("specific_drive_power_J_per_g", float("nan"))
        lo = fs["large_overlaps"]
        worst, n_all, n_down = edge_overlaps(case, f, 0.0 if t_late is None else t_late)
        r_mm = si_length(case["barrel"].get("hopper_edge_radius", "0 mm")) * 1e3
        print(f"| {label} | {r_mm:g} | {thr:.2f} +- {thr_se:.2f} | "
              f"{power:.1f} +- {batch_se(tq) * omega:.1f} | {torque:.3f} +- {batch_se(tq):.3f} | "
              f"{jg:.1f} | {lo['contact_steps']} | "
              f"{100 * lo['max_fraction_of_radius']:.1f} | {n_all} ({n_down}) | {100 * worst:.1f} | "
              f"{s['energy_ledger_J']['residual_rel']:.1e} | {s['wall_time_s']:.0f} | "
              f"{fs['dem_particle_steps_per_s']:.3g} |")


if __name__ == "__main__":
    main()
