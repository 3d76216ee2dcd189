#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Validation: throughput and specific drive power of the reduced 30 mm test stand (cases/quickstart.yaml)
against screw speed, beside the block-flow baseline.

Expected direction (seed paper, Figure 5 left and its DoE; block-flow theory): throughput rises with screw
speed; in the seed's experiments the drive power rises less than proportionally to the output. The study
passes when the DEM throughput rises monotonically with speed. It writes validation/report/feed_speed.md
and feed_speed.png and exits 1 if the expected direction does not hold.

Usage: /usr/bin/python3 validation/feed_speed/run.py [--speeds 150,300,450] [--bin build/app/granutherm]
Cost: one quickstart run per speed (about 4 minutes each on one core).
"""
import argparse
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# the quickstart as this study measured it (2026-12): the outlet zone, 1.5 s from a filled channel, EDEM's
# loading stiffness; the quickstart itself has since moved to the plate, runs until stationary and uses the
# plastic loading stiffness (issue 19)
ZONE_QUICKSTART = ["outlet.back_pressure_by=zone", "feed_run.until=duration", "feed_run.duration=1.5 s",
                   "feed_run.measure_after=0.9 s", "feed_run.initial_fill=channel", "contact.hysteretic_loading=edem"]

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speeds", default="150,300,450", help="screw speeds [rpm], comma separated")
    ap.add_argument("--bin", default=os.path.join(ROOT, "build/app/granutherm"))
    ap.add_argument("--out", default=os.path.join(ROOT, "validation/report"))
    ap.add_argument("--work", default=os.path.join(ROOT, "out/validation/feed_speed"))
    a = ap.parse_args()
    speeds = [float(s) for s in a.speeds.split(",")]
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for n in speeds:
        out = os.path.join(a.work, f"n{int(n)}")
        cmd = [a.bin, "run", os.path.join(ROOT, "cases/quickstart.yaml"), "-o", out, "-j", "1", "-q",
               "--set", f"screw.speed={n:g} rpm"] + [x for z in ZONE_QUICKSTART for x in ("--set", z)]
        print(" ".join(cmd), flush=True)
        subprocess.run(cmd, check=True)
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
        bf = s.get("block_flow", {})
        rows.append({"rpm": n, "kg_h": s["throughput_kg_per_h"], "W": s["drive_power_W"],
                     "J_g": s.get("specific_drive_power_J_per_g", float("nan")), "Nm": s["torque_Nm"],
                     "stationary": s["feed_section"]["throughput_stationarity_kg_per_h"]["stationary"],
                     "zone": s["feed_section"]["outlet_zone_force_mean_N"] / s["feed_section"]["outlet_zone_force_set_N"],
                     "residual": s["energy_ledger_J"]["residual_rel"],
                     "bf_kg_h": bf.get("throughput_kg_per_h"), "bf_J_g": bf.get("specific_drive_power_J_per_g"),
                     "wall_s": s["wall_time_s"]})
    ok = all(rows[k + 1]["kg_h"] > rows[k]["kg_h"] for k in range(len(rows) - 1))
    fig, ax = plt.subplots(1, 2, figsize=(9, 3.6))
    x = [r["rpm"] for r in rows]
    ax[0].plot(x, [r["kg_h"] for r in rows], "o-", label="DEM")
    if all(r["bf_kg_h"] for r in rows):
        ax[0].plot(x, [r["bf_kg_h"] for r in rows], "s--", label="block flow")
    ax[0].set_xlabel("screw speed [rpm]")
    ax[0].set_ylabel("throughput [kg/h]")
    ax[0].legend()
    ax[1].plot(x, [r["J_g"] for r in rows], "o-", label="DEM")
    if all(r["bf_J_g"] for r in rows):
        ax[1].plot(x, [r["bf_J_g"] for r in rows], "s--", label="block flow")
    ax[1].set_xlabel("screw speed [rpm]")
    ax[1].set_ylabel("specific drive power [J/g]")
    ax[1].legend()
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "feed_speed.png"), dpi=110)
    lines = ["# Feed section: throughput against screw speed (reduced 30 mm test stand)", "",
             "Case `cases/quickstart.yaml` with `screw.speed` set; one run per speed on one core. Expected "
             "direction: the throughput rises with the screw speed (seed paper Figure 5; block flow).", "",
             "| rpm | throughput kg/h | stationary | drive W | torque N m | J/g | zone force / set | ledger residual | block flow kg/h | block flow J/g | wall s |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['rpm']:g} | {r['kg_h']:.3g} | {r['stationary']} | {r['W']:.4g} | {r['Nm']:.3g} | "
                     f"{r['J_g']:.3g} | {r['zone']:.2f} | {r['residual']:.1e} | {r['bf_kg_h'] or float('nan'):.3g} | "
                     f"{r['bf_J_g'] or float('nan'):.3g} | {r['wall_s']:.0f} |")
    lines += ["", f"Result: **{'PASS' if ok else 'FAIL'}** (throughput {'rises' if ok else 'does not rise'} "
              "monotonically with speed).", "",
              "The outlet zone applies the set pressure only in proportion to its fill (docs/feed-section.md); "
              "the column 'zone force / set' says how much of the 36 bar was applied.", "",
              "![throughput and specific drive power](feed_speed.png)", ""]
    with open(os.path.join(a.out, "feed_speed.md"), "w") as f:
        f.write("\n".join(lines))
    print("\n".join(lines))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
