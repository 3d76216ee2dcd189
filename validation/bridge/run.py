#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Validation: the bridge to the thermal steady state against a fully coupled run (issue 7,
docs/coupled-heat.md).

The case (validation/bridge/case.yaml) is the quickstart's machine with a shorter hopper opening at 450 rpm,
run 9 s with the barrel's heat capacity scaled by 1e-3 (in both runs: the steady state does not depend on
it), so that the fully coupled DEM run itself reaches the thermal steady state: its measurement window
(6-9 s) gives the fully coupled answers (granule outlet temperature of the granules that left, thermocouple
readings averaged over the window, bore heat flow); the bridge, started from that window, gives the bridged ones.
Criterion (issue 7): the bridged temperature rises within 2 % of the fully coupled ones - the granule outlet
temperature rise and the thermocouple rises. The fully coupled run must itself be steady (its barrel and
granule storage small against the heat flows), else the comparison is reported as not conclusive (FAIL).

Usage: /usr/bin/python3 validation/bridge/run.py [--bin build/app/granutherm] [--reuse OUT]
Writes validation/report/bridge.md and bridge.png; exit 1 when the criterion does not hold.
Cost: one run of about 4e9 particle-steps (about 20 minutes on one core).
"""
import argparse
import csv
import json
import os
import subprocess
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TOL = 0.02


def timeseries(out):
    with h5py.File(os.path.join(out, "run.h5"), "r") as f:
        g = f["timeseries"]
        return {k: g[k][:] for k in g.keys()}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default=os.path.join(ROOT, "build/app/granutherm"))
    ap.add_argument("--reuse", help="an existing output folder of the case (skip the run)")
    ap.add_argument("--out", default=os.path.join(ROOT, "validation/report"))
    ap.add_argument("--work", default=os.path.join(ROOT, "out/validation/bridge"))
    ap.add_argument("-j", default="1")
    a = ap.parse_args()
    out = a.reuse or a.work
    if not a.reuse:
        cmd = [a.bin, "run", os.path.join(ROOT, "validation/bridge/case.yaml"), "-o", out, "-j", a.j, "-q"]
        print(" ".join(cmd), flush=True)
        subprocess.run(cmd, check=True)
    s = json.load(open(os.path.join(out, "summary.json")))
    h = s["heat"]
    win = h["dem_window"]
    T_feed = s["granule_feed_T_degC"]
    ts = timeseries(out)
    rows = []  # (quantity, fully coupled, bridged) as rises above the feed temperature [K] or flows [W]
    rows.append(("granule outlet temperature rise [K]", win["granule_outlet_T_mean_degC"] - T_feed,
                 s["granule_outlet_T_mean_degC"] - T_feed))
    # the fully coupled thermocouples: their mean over the measurement window. With the barrel's heat capacity
    # scaled down the wall follows the instantaneous heat input (the readings scatter by about 1 K), and the
    # field is linear in its sources: the window mean of the field is the field of the window-mean sources,
    # which is what the bridge solves for.
    meas = ts["measuring"] > 0.5
    for tc in s.get("thermocouples", []):
        col = "thermocouple_" + tc["name"] + "_K"
        if col in ts:
            x = ts[col][meas] - 273.15
            rows.append((f"thermocouple {tc['name']} rise [K]", float(x.mean()) - T_feed, tc["T_degC"] - T_feed))
    bore_c, bore_b = win["bore_heat_flow_W"], s["barrel_heat_flow_W"]
    # is the fully coupled window steady? barrel and granule storage against the heat flows
    storage = abs(win["barrel_storage_W"]) / max(abs(bore_c), 1e-30)
    g_storage = abs(win["granule_storage_W"]) / max(abs(s["drive_power_W"]), 1e-30)
    steady = storage < 0.02 and g_storage < 0.02
    results = []
    ok = steady
    for name, c, b in rows:
        dev = (b - c) / c if c != 0 else float("inf")
        passed = abs(dev) <= TOL
        ok = ok and passed
        results.append((name, c, b, dev, passed))
    stat = s["feed_section"]["throughput_stationarity_kg_per_h"]

    os.makedirs(a.out, exist_ok=True)
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    t = ts["time"]
    for k in ts:
        if k.startswith("thermocouple_"):
            ax[0].plot(t, ts[k] - 273.15, label=k[len("thermocouple_"):-2])
    ax[0].plot(t, ts["granule_T_mean_K"] - 273.15, "k--", label="granules in the machine (mean)")
    ax[0].axvspan(s["feed_section"]["measure_after_s"], t[-1], color="0.9")
    ax[0].set_xlabel("DEM time [s]")
    ax[0].set_ylabel("temperature [degC]")
    ax[0].set_title("fully coupled run (shaded: measurement window)")
    ax[0].legend(fontsize=7)
    names = [r[0].replace(" rise [K]", "") for r in results]
    x = range(len(results))
    ax[1].bar([i - 0.2 for i in x], [r[1] for r in results], 0.4, label="fully coupled")
    ax[1].bar([i + 0.2 for i in x], [r[2] for r in results], 0.4, label="bridged")
    ax[1].set_xticks(list(x))
    ax[1].set_xticklabels(names, rotation=30, ha="right", fontsize=7)
    ax[1].set_ylabel("rise above the feed temperature [K]")
    ax[1].legend()
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "bridge.png"), dpi=110)

    md = ["# Validation: bridge to the thermal steady state against a fully coupled run", "",
          f"Case: `validation/bridge/case.yaml` ({s['screw_speed_rpm']:.0f} rpm, {s['back_pressure_bar']:.0f} bar, "
          f"{s['simulated_time_s']:.1f} s simulated, window {s['feed_section']['window_s']:.1f} s from "
          f"{s['feed_section']['measure_after_s']:.1f} s; barrel heat capacity scaled by 1e-3 in both). "
          f"Produced by `validation/bridge/run.py`.", "",
          f"Throughput {s['throughput_kg_per_h']:.2f} kg/h (stationary: {stat['stationary']}), drive power "
          f"{s['drive_power_W']:.1f} W, residence time of hopper granules: "
          f"{s['feed_section']['residence_time'].get('mean_s', float('nan')):.2f} s mean "
          f"({s['feed_section']['residence_time']['granules']} granules).", "",
          f"Fully coupled window steady: barrel storage {storage:.2%} of its bore heat flow, granule storage "
          f"{g_storage:.2%} of the drive power (both must be below 2 %): **{'yes' if steady else 'NO'}**.", "",
          f"Bore heat flow: fully coupled {bore_c:.3f} W, bridged {bore_b:.3f} W; bridged time "
          f"{h['bridge']['time_s']:.0f} s (steady: {h['bridge']['steady']}).", "",
          f"Criterion: bridged rise within {TOL:.0%} of the fully coupled rise.", "",
          "| quantity | fully coupled | bridged | deviation | |", "| --- | --- | --- | --- | --- |"]
    for name, c, b, dev, passed in results:
        md.append(f"| {name} | {c:.4f} | {b:.4f} | {dev:+.2%} | {'PASS' if passed else 'FAIL'} |")
    md += ["", f"**Result: {'PASS' if ok else 'FAIL'}**", "", "![bridge](bridge.png)", ""]
    with open(os.path.join(a.out, "bridge.md"), "w") as f:
        f.write("\n".join(md))
    print("\n".join(md))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
