#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Plots of a feed-section run: granules, throughput (cumulative outflow), drive torque and outlet-zone
force over time; the power split of the measurement window (exact, by partner and mechanism, beside the
seed paper's estimator); and the axial profiles (dissipation by partner, barrel normal stress, solid
fraction) along the screw.

Usage: /usr/bin/python3 post/plot_feed.py OUT        (reads OUT/run.h5 and OUT/summary.json)
Writes OUT/feed_history.png, OUT/power_split.png and OUT/axial_profiles.png. Uses Debian's python3-h5py
and python3-matplotlib (Agg backend, no display needed).
"""
import json
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def history(out, ts, s):
    t = ts["time"][:]
    meas = ts["measuring"][:] > 0.5
    fig, ax = plt.subplots(4, 1, figsize=(7, 9), sharex=True)
    ax[0].plot(t, ts["granules"][:], label="in the machine")
    ax[0].plot(t, ts["granules_left"][:], label="left through the outlet")
    ax[0].set_ylabel("granules")
    ax[0].legend()
    ax[1].plot(t, ts["torque_Nm"][:], lw=0.5)
    ax[1].axhline(s["torque_Nm"], color="k", ls="--", lw=0.8, label="window mean")
    ax[1].set_ylabel("drive torque [N m]")
    ax[1].legend()
    if "outlet_plate_force_N" in ts:  # back_pressure_by: plate
        ax[2].plot(t, ts["outlet_plate_force_N"][:], lw=0.5, label="granules on the plate")
        ax[2].axhline(s["feed_section"]["outlet_plate_force_set_N"], color="k", ls="--", lw=0.8, label="p x A (set)")
        ax[2].set_ylabel("outlet plate force [N]")
        gap = ax[2].twinx()
        gap.plot(t, ts["outlet_plate_opening_mm"][:], lw=0.5, color="tab:red", label="opening")
        gap.set_ylabel("plate opening [mm]", color="tab:red")
    else:
        ax[2].plot(t, ts["outlet_zone_force_N"][:], lw=0.5, label="applied")
        ax[2].axhline(s["feed_section"]["outlet_zone_force_set_N"], color="k", ls="--", lw=0.8, label="p x A (set)")
        ax[2].set_ylabel("outlet zone force [N]")
    ax[2].legend()
    ax[3].plot(t, ts["drive_work_J"][:], label="drive work")
    ax[3].plot(t, ts["dissipated_J"][:], label="dissipated")
    ax[3].plot(t, ts["outlet_work_J"][:], label="work on the outlet")
    ax[3].plot(t, ts["ledger_residual_J"][:], label="ledger residual")
    ax[3].set_ylabel("energy [J]")
    ax[3].set_xlabel("time [s]")
    ax[3].legend()
    if meas.any():
        for a in ax:
            a.axvspan(t[meas][0], t[-1], color="0.9", zorder=0)
    # every number with its standard error and whether its window was stationary
    st = s.get("stationarity", {})
    verdict = "" if not st else ("stationary" if st.get("stationary") else "NOT stationary")

    def pm(key, unit):
        se = s.get(key.replace("_kg_per_h", "_std_error_kg_per_h").replace("_W", "_std_error_W"))
        return f"{s[key]:.3g} ± {se:.2g} {unit}" if se is not None else f"{s[key]:.3g} {unit}"
    fig.suptitle(f"{s.get('case', '')}: measurement window shaded; {pm('throughput_kg_per_h', 'kg/h')}, "
                 f"{pm('drive_power_W', 'W')}" + (f" ({verdict})" if verdict else ""))
    fig.tight_layout()
    path = os.path.join(out, "feed_history.png")
    fig.savefig(path, dpi=110)
    return path


def power_split(out, s):
    fig, ax = plt.subplots(1, 3, figsize=(11, 3.8))
    for a, key, title in ((ax[0], "power_by_partner_W", "exact, by partner"),
                          (ax[1], "power_by_mechanism_W", "exact, by mechanism"),
                          (ax[2], "power_estimator_W", "seed estimator P_i")):
        d = s[key]
        a.bar(list(d.keys()), list(d.values()))
        a.set_title(title)
        a.set_ylabel("power [W]")
        a.tick_params(axis="x", rotation=45)
    fig.suptitle(f"drive power {s['drive_power_W']:.4g} W (torque {s['torque_Nm']:.3g} N m)")
    fig.tight_layout()
    path = os.path.join(out, "power_split.png")
    fig.savefig(path, dpi=110)
    return path


def axial(out, s):
    segs = s["feed_section"]["segments"]
    z = [0.5e3 * (g["z_begin_m"] + g["z_end_m"]) for g in segs]
    fig, ax = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    for k in ("barrel", "screw_root", "screw_flight", "granule"):
        ax[0].plot(z, [g["power_by_partner_W"][k] for g in segs], "o-", label=k)
    ax[0].set_ylabel("dissipation [W]")
    ax[0].legend()
    ax[1].plot(z, [g["barrel_normal_stress_Pa"] * 1e-5 for g in segs], "o-")
    ax[1].set_ylabel("barrel normal stress [bar]")
    ax[2].plot(z, [g["solid_fraction"] for g in segs], "o-")
    ax[2].set_ylabel("solid fraction [-]")
    ax[2].set_xlabel("axial position z [mm] (0: closed end)")
    fig.tight_layout()
    path = os.path.join(out, "axial_profiles.png")
    fig.savefig(path, dpi=110)
    return path


def main(argv):
    if len(argv) != 2:
        print(__doc__)
        return 2
    out = argv[1]
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    if "feed_section" not in s:
        print(f"{out}: not a feed-section run", file=sys.stderr)
        return 2
    with h5py.File(os.path.join(out, "run.h5"), "r") as h5:
        paths = [history(out, h5["timeseries"], s)]
    paths += [power_split(out, s), axial(out, s)]
    for p in paths:
        print(f"plot: {p}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
