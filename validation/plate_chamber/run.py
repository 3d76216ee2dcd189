#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Validation study: how the plate's chamber length and its gap (the cone's stroke) change the answers, issue 19.

The reduced test stand (cases/quickstart.yaml: 4 mm PA6 spheres, 60 mm opening, 2 D of screw, 600 rpm,
36 bar by the force-controlled plate), each point run until stationary (docs/feed-section.md#run-until-
stationary) from the case's compacted fill:
  chamber_length 4, 8 (the case), 16 mm at max_opening 8 mm;
  max_opening 5 mm at chamber_length 8 mm (just above the opening the 8 mm case runs at: mean 4.6, max 5.9 mm).
Reduced, not the full stand: one stationary point of the full stand costs hours on one core (validation/
report/test_stand.md); the reduced stand's points take a few minutes each.

Resumable: a point with a summary is done; one with a checkpoint continues with --restart. Writes
validation/report/plate_chamber.md (with validation/plate_chamber/reading.md appended, the study's reading
and recommendation) and keeps each summary in validation/report/plate_chamber/NAME.json.

Usage: /usr/bin/python3 validation/plate_chamber/run.py [--bin build/app/granutherm] [-j 1]
       [--work out/validation/plate_chamber] [--page]
"""
import argparse
import json
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CASE = os.path.join(ROOT, "cases/quickstart.yaml")
REPORT = os.path.join(ROOT, "validation/report")
KEEP = os.path.join(REPORT, "plate_chamber")
POINTS = [("chamber4_open8", 4, 8), ("chamber8_open8", 8, 8), ("chamber16_open8", 16, 8),
          ("chamber8_open5", 8, 5)]


def run_point(a, nm, chamber, opening):
    out = os.path.join(a.work, nm)
    if not os.path.exists(os.path.join(out, "summary.json")):
        run(a, out, chamber, opening)
    if os.path.exists(os.path.join(out, "summary.json")):
        os.makedirs(KEEP, exist_ok=True)
        shutil.copy(os.path.join(out, "summary.json"), os.path.join(KEEP, nm + ".json"))


def run(a, out, chamber, opening):
    cmd = [a.bin, "run", CASE, "-o", out, "-j", a.j, "-q", "--set", f"outlet.plate.chamber_length={chamber} mm",
           "--set", f"outlet.plate.max_opening={opening} mm"]
    if os.path.exists(os.path.join(out, "checkpoint.bin")):
        cmd += ["--restart", os.path.join(out, "checkpoint.bin")]
    print(" ".join(cmd), flush=True)
    subprocess.run(cmd, check=False)


def pm(s, key, se, d=3):
    return f"{s[key]:.{d}g} ± {s[se]:.2g}" if key in s and se in s else "-"


def page():
    lines = ["# The plate's chamber length and gap (issue 19)", "",
             "Written by `validation/plate_chamber/run.py`. The reduced test stand (cases/quickstart.yaml: 4 mm "
             "PA6 spheres, 60 mm opening, 2 D of screw, 600 rpm, 36 bar by the plate), each point run until "
             "stationary from the compacted fill; window means ± their standard errors. **Reduced**: the full "
             "stand's points cost hours each (test_stand.md), so the study is on the quickstart's machine; its "
             "chamber and stroke are the full stand's (8 mm, 8 mm).", "",
             "| chamber [mm] | stroke [mm] | stationary | window [rev] | throughput [kg/h] | drive power [W] | "
             "specific [J/g] | plate power [W] | plate mean bar | opening mean / max [mm] | closed | "
             "pinches (share of dissipation) | largest pinch | wall [min] |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for nm, chamber, opening in POINTS:
        f = os.path.join(KEEP, nm + ".json")
        if not os.path.exists(f):
            lines.append(f"| {chamber} | {opening} | not run yet |" + " |" * 11)
            continue
        s = json.load(open(f))
        st, fs = s.get("stationarity", {}), s["feed_section"]
        pin = fs.get("pinches", {})
        lines.append(
            f"| {chamber} | {opening} | {'yes' if st.get('stationary') else '**no**'} | "
            f"{st.get('revolutions_in_window', 0)} | {pm(s, 'throughput_kg_per_h', 'throughput_std_error_kg_per_h')} | "
            f"{pm(s, 'drive_power_W', 'drive_power_std_error_W')} | "
            f"{pm(s, 'specific_drive_power_J_per_g', 'specific_drive_power_std_error_J_per_g')} | "
            f"{s['power_by_partner_W'].get('outlet_plate', 0):.3g} | {fs.get('outlet_plate_pressure_mean_bar', 0):.2f} | "
            f"{fs.get('outlet_plate_opening_mean_mm', 0):.2f} / {fs.get('outlet_plate_opening_max_mm', 0):.2f} | "
            f"{100 * fs.get('outlet_plate_closed_fraction', 0):.0f} % | "
            f"{100 * pin.get('share_of_dissipation', 0):.1f} % | {100 * pin.get('max_fraction_of_radius', 0):.0f} % of R | "
            f"{s.get('wall_time_s', 0) / 60:.1f} |")
    reading = os.path.join(ROOT, "validation/plate_chamber/reading.md")
    if os.path.exists(reading):
        lines += ["", open(reading).read().rstrip()]
    with open(os.path.join(REPORT, "plate_chamber.md"), "w") as out:
        out.write("\n".join(lines) + "\n")
    print("wrote", os.path.join(REPORT, "plate_chamber.md"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default=os.path.join(ROOT, "build/app/granutherm"))
    ap.add_argument("--work", default=os.path.join(ROOT, "out/validation/plate_chamber"))
    ap.add_argument("-j", default="1")
    ap.add_argument("--page", action="store_true", help="only write the page from the kept summaries")
    a = ap.parse_args()
    if not a.page:
        for nm, chamber, opening in POINTS:
            run_point(a, nm, chamber, opening)
    page()
    return 0


if __name__ == "__main__":
    sys.exit(main())
