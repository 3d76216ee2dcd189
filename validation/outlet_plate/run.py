#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Validation: the force-controlled annular pressure plate against the body-force zone (issue 5,
options 1 and 2 of docs/physics/screw-geometry-and-block-flow.md#back-pressure-options, docs/feed-section.md).

Two runs of the quickstart's machine at 36 bar (reduced 30 mm test stand, 4 mm PA6 spheres, 300 rpm, heat
bridged): cases/quickstart.yaml with the seed's body-force zone (outlet.back_pressure_by: zone, limited), and
validation/outlet_plate/case.yaml with the plate beyond an 8 mm chamber after the flight's end (the test
stand's spring-loaded cone).

Criteria for the plate run (each can fail):
  1. the plate holds the set pressure: window mean of the granules' force on it within 2 % of p x annulus;
  2. it discharges steadily: off its seat for at least 99 % of the window, something leaves, and the
     throughput passes the run's stationarity test;
  3. the machine's DEM energy ledger closes to 1e-3 of the drive work;
  4. the enthalpy balance m_dot dh + p work = W_diss + Q_dot closes to 1 % of W_diss.
The comparison with the zone is reported, not judged: which outlet model is right is a question for the test
stand's measurements, which the seed paper does not tabulate for this reduced machine.

Usage: /usr/bin/python3 validation/outlet_plate/run.py [--bin build/app/granutherm] [--reuse-zone OUT]
       [--reuse-plate OUT] [-j 2]
Writes validation/report/outlet_plate.md and outlet_plate.png; exit 1 when a criterion fails.
Cost: two runs of 1.5 s, about 3 and 4.5 minutes on 2 threads.
"""
import argparse
import json
import os
import subprocess
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


# the quickstart as this study measured it (2026-12): the zone, 300 rpm, 1.5 s from a filled channel, EDEM's
# loading stiffness; the quickstart itself has since moved to the plate, 600 rpm, until stationary and the
# plastic loading stiffness (issue 19)
ZONE_QUICKSTART = ["outlet.back_pressure_by=zone", "screw.speed=300 rpm", "feed_run.until=duration",
                   "feed_run.duration=1.5 s", "feed_run.measure_after=0.9 s", "feed_run.initial_fill=channel",
                   "contact.hysteretic_loading=edem"]


def run(binary, case, out, jobs, sets=()):
    cmd = [binary, "run", case, "-o", out, "-j", jobs, "-q"] + [x for s in sets for x in ("--set", s)]
    print(" ".join(cmd), flush=True)
    subprocess.run(cmd, check=True)


def timeseries(out):
    with h5py.File(os.path.join(out, "run.h5"), "r") as f:
        g = f["timeseries"]
        return {k: g[k][:] for k in g.keys()}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default=os.path.join(ROOT, "build/app/granutherm"))
    ap.add_argument("--reuse-zone", help="an existing output folder of cases/quickstart.yaml")
    ap.add_argument("--reuse-plate", help="an existing output folder of validation/outlet_plate/case.yaml")
    ap.add_argument("--out", default=os.path.join(ROOT, "validation/report"))
    ap.add_argument("--work", default=os.path.join(ROOT, "out/validation/outlet_plate"))
    ap.add_argument("-j", default="2")
    a = ap.parse_args()
    zone_out = a.reuse_zone or os.path.join(a.work, "zone")
    plate_out = a.reuse_plate or os.path.join(a.work, "plate")
    if not a.reuse_zone:
        run(a.bin, os.path.join(ROOT, "cases/quickstart.yaml"), zone_out, a.j, ZONE_QUICKSTART)
    if not a.reuse_plate:
        run(a.bin, os.path.join(ROOT, "validation/outlet_plate/case.yaml"), plate_out, a.j)
    z = json.load(open(os.path.join(zone_out, "summary.json")))
    p = json.load(open(os.path.join(plate_out, "summary.json")))
    zf, pf = z["feed_section"], p["feed_section"]

    # 1-4: the plate run's criteria
    checks = []
    rel = pf["outlet_plate_force_mean_N"] / pf["outlet_plate_force_set_N"] - 1.0
    checks.append(("plate force: window mean against p x annulus", f"{pf['outlet_plate_force_mean_N']:.1f} N "
                   f"of {pf['outlet_plate_force_set_N']:.1f} N ({rel:+.2%})", "within 2 %", abs(rel) <= 0.02))
    closed = pf["outlet_plate_closed_fraction"]
    stat = pf["throughput_stationarity_kg_per_h"]
    steady = closed <= 0.01 and p["throughput_kg_per_h"] > 0.0 and stat["stationary"]
    checks.append(("steady discharge", f"closed {closed:.1%} of the window, {p['throughput_kg_per_h']:.1f} kg/h "
                   f"(halves {stat['first_half']:.1f} / {stat['second_half']:.1f} +- "
                   f"{stat['difference_std_error']:.1f})", "closed <= 1 %, stationary", steady))
    led = p["energy_ledger_J"]["residual_rel"]
    checks.append(("DEM energy ledger", f"residual {led:.2e} of the drive work", "<= 1e-3", abs(led) <= 1e-3))
    eb = p["enthalpy_balance_W"]
    checks.append(("enthalpy balance", f"residual {eb['residual']:+.2f} W ({eb['residual_rel']:+.2%} of W_diss)",
                   "<= 1 %", abs(eb["residual_rel"]) <= 0.01))
    ok = all(c[3] for c in checks)

    # the comparison
    A_zone = zf["annulus_area_m2"]  # the channel's cross-section, the zone's area
    zone_bar = zf["outlet_zone_force_mean_N"] / A_zone * 1e-5
    rows = [
        ("outlet pressure applied (window mean) [bar]", zone_bar, pf["outlet_plate_pressure_mean_bar"]),
        ("throughput [kg/h]", z["throughput_kg_per_h"], p["throughput_kg_per_h"]),
        ("torque [N m]", z["torque_Nm"], p["torque_Nm"]),
        ("drive power [W]", z["drive_power_W"], p["drive_power_W"]),
        ("specific drive power [J/g]", z.get("specific_drive_power_J_per_g", float("nan")),
         p.get("specific_drive_power_J_per_g", float("nan"))),
        ("outlet work [W]", z["energy_ledger_J"]["outlet_work"] / zf["window_s"],
         p["energy_ledger_J"]["outlet_work"] / pf["window_s"]),
    ]
    for k in ["barrel", "screw_root", "screw_flight", "granule", "outlet_plate"]:
        rows.append((f"dissipation: {k} [W]", z["power_by_partner_W"].get(k, 0.0), p["power_by_partner_W"].get(k, 0.0)))
    rows += [
        ("granule outlet temperature [degC]", z["granule_outlet_T_mean_degC"], p["granule_outlet_T_mean_degC"]),
        ("barrel heat flow through the bore [W]", z["barrel_heat_flow_W"], p["barrel_heat_flow_W"]),
        ("largest overlap [fraction of the radius]", zf["large_overlaps"]["max_fraction_of_radius"],
         pf["large_overlaps"]["max_fraction_of_radius"]),
        ("contact-steps beyond 30 % of the radius", zf["large_overlaps"]["contact_steps"],
         pf["large_overlaps"]["contact_steps"]),
    ]
    bf = p.get("block_flow", {})
    # the plate's chamber: the last segment (the segments run to the seat; the chamber is shorter than a lead)
    ch = pf["segments"][-1]
    ch_w = ch["power_by_partner_W"]
    ch_total = sum(ch_w.values())

    # plot: the outlet force of each model and the plate's opening
    tz, tp = timeseries(zone_out), timeseries(plate_out)
    fig, ax = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    ax[0].plot(tz["time"], tz["outlet_zone_force_N"] / A_zone * 1e-5, lw=0.5, label="zone (limited)")
    ax[0].plot(tp["time"], tp["outlet_plate_force_N"] / pf["outlet_plate_area_m2"] * 1e-5, lw=0.5,
               label="plate")
    ax[0].axhline(p["back_pressure_bar"], color="k", ls="--", lw=0.8, label="set")
    ax[0].set_ylabel("outlet pressure applied [bar]")
    ax[0].set_ylim(0, 2.5 * p["back_pressure_bar"])
    ax[0].legend()
    ax[1].plot(tp["time"], tp["outlet_plate_opening_mm"], lw=0.8, color="tab:red")
    ax[1].set_ylabel("plate opening [mm]")
    ax[1].set_xlabel("time [s]")
    for x in ax:
        x.axvline(pf["measure_after_s"], color="grey", lw=0.5)
    fig.tight_layout()
    os.makedirs(a.out, exist_ok=True)
    fig.savefig(os.path.join(a.out, "outlet_plate.png"), dpi=110)

    md = ["# Validation: the force-controlled pressure plate against the body-force zone", "",
          "The quickstart's machine (reduced 30 mm test stand, 4 mm PA6 spheres, 300 rpm, 36 bar, heat bridged) "
          "with the seed's body-force zone (`cases/quickstart.yaml`) and with the force-controlled annular plate "
          "beyond an 8 mm chamber after the flight's end (`validation/outlet_plate/case.yaml`; option 1 of "
          "docs/physics/screw-geometry-and-block-flow.md#back-pressure-options, docs/feed-section.md). "
          "Measurement window: the last "
          f"{pf['window_s']:.2f} s of {p['simulated_time_s']:.2f} s.", "",
          "## Criteria (the plate run)", "", "| check | measured | criterion | result |", "|---|---|---|---|"]
    for name, val, crit, passed in checks:
        md.append(f"| {name} | {val} | {crit} | {'PASS' if passed else 'FAIL'} |")
    md += ["", "## Zone against plate", "", "| quantity | zone | plate |", "|---|---|---|"]
    for name, zv, pv in rows:
        fmtv = (lambda v: f"{v:.4g}") if not isinstance(zv, int) else (lambda v: f"{v}")
        md.append(f"| {name} | {fmtv(zv)} | {fmtv(pv)} |")
    if bf.get("can_build_pressure"):
        md += ["", f"Block flow (Darnell-Mol, the same frictions, 36 bar): {bf['throughput_kg_per_h']:.1f} kg/h, "
               f"{bf['torque_Nm']:.2f} N m, {bf['drive_power_W']:.0f} W, {bf['specific_drive_power_J_per_g']:.1f} J/g."]
    md += ["", "## Reading", "",
           f"- The zone applies only {zone_bar / p['back_pressure_bar']:.0%} of the set pressure (its force grows "
           "with its fill, docs/feed-section.md); the plate applies the set pressure, as the test stand's cone "
           "does.",
           "- The plate does almost no net work: at a steady opening the granules' force on it does no work on "
           "average; the p V work that the zone books as outlet work is dissipated instead, by the granules "
           "squeezed through the gap (plate, flange and granule contacts) and in the compacted chamber.",
           "- With the plate the screw conveys more and draws more power at the same set pressure. "
           f"{ch_total:.0f} W of the plate run's {p['drive_power_W']:.0f} W are dissipated in the chamber "
           f"({ch['z_begin_m'] * 1e3:.0f}-{ch['z_end_m'] * 1e3:.0f} mm, solid fraction {ch['solid_fraction']:.2f}, "
           f"barrel normal stress {ch['barrel_normal_stress_Pa'] * 1e-5:.1f} bar): "
           + ", ".join(f"{k} {v:.0f} W" for k, v in ch_w.items() if v >= 0.5)
           + ". The turning root and the flight's end shear the compacted bed there; the chamber is a "
           "modelling choice (`outlet.plate.chamber_length`) standing in for the space between the screw's tip "
           "and the cone, so this part of the drive power depends on it. Why the throughput is higher is not "
           "analysed here: the zone's body force acts on every granule in the last part of the channel, loose "
           "or packed, while the plate's pressure reaches the channel only through the chamber's bed.",
           "- At the full 36 bar the hysteretic PA6 contacts reach overlaps of up to the fraction in the table: "
           "the law's plastic flattening, far beyond its small-strain basis; the case's overlap guard is "
           "therefore 80 % of the radius (quickstart: 45 %).", "",
           f"**Result: {'PASS' if ok else 'FAIL'}**", "", "![outlet plate](outlet_plate.png)", ""]
    with open(os.path.join(a.out, "outlet_plate.md"), "w") as f:
        f.write("\n".join(md))
    print("\n".join(md))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
