#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Validation study: how the plate's chamber length and its gap (the cone's stroke) change the answers, issue 19.

The reduced test stand (cases/quickstart.yaml: 4 mm PA6 spheres, 60 mm opening, 2 D of screw, 600 rpm,
36 bar by the force-controlled plate), each point run until stationary (docs/feed-section.md#run-until-
stationary) from the case's compacted fill, with each loading stiffness of the hysteretic law (--law:
contact.hysteretic_loading tabor, the case's, or edem, the one the study first ran with):
  chamber_length 2 (the case), 4, 6, 8, 16 mm at max_opening 8 mm;
  max_opening 5 mm at chamber_length 8 mm (edem) or 2 mm (tabor), just above the opening they run at.
Reduced, not the full stand: one stationary point of the full stand costs hours on one core (validation/
report/test_stand.md); the reduced stand's points take a few minutes each.

Resumable: a point with a summary is done; one with a checkpoint continues with --restart; one that
stopped (a guard) is kept as NAME.failed.txt with its diagnosis and not rerun. Writes
validation/report/plate_chamber.md (both laws' tables, then validation/plate_chamber/reading.md, the
study's reading and recommendation) and keeps each summary in validation/report/plate_chamber/LAW/NAME.json.

Usage: /usr/bin/python3 validation/plate_chamber/run.py [--bin build/app/granutherm] [-j 1] [--law tabor]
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
LAWS = ("tabor", "edem")
CHAMBERS = [(f"chamber{c}_open8", c, 8) for c in (2, 4, 6, 8, 16)]
POINTS = {"tabor": CHAMBERS + [("chamber2_open5", 2, 5)], "edem": CHAMBERS + [("chamber8_open5", 8, 5)]}


def keep_dir(law):
    return os.path.join(REPORT, "plate_chamber", law)


def run_point(a, nm, chamber, opening):
    out = os.path.join(a.work, a.law, nm)
    KEEP = keep_dir(a.law)
    failed = os.path.join(KEEP, nm + ".failed.txt")
    if not os.path.exists(os.path.join(out, "summary.json")) and not os.path.exists(failed):
        r = run(a, out, chamber, opening)
        if r.returncode != 0 and not os.path.exists(os.path.join(out, "summary.json")):
            os.makedirs(KEEP, exist_ok=True)  # a run that stopped: its diagnosis (deterministic: not rerun)
            err = [x for x in r.stdout.splitlines() if x.startswith("error:")]
            open(failed, "w").write((err[-1] if err else f"exit code {r.returncode}") + "\n")
    if os.path.exists(os.path.join(out, "summary.json")):
        os.makedirs(KEEP, exist_ok=True)
        shutil.copy(os.path.join(out, "summary.json"), os.path.join(KEEP, nm + ".json"))


def run(a, out, chamber, opening):
    cmd = [a.bin, "run", CASE, "-o", out, "-j", a.j, "-q", "--set", f"outlet.plate.chamber_length={chamber} mm",
           "--set", f"outlet.plate.max_opening={opening} mm", "--set", f"contact.hysteretic_loading={a.law}"]
    if os.path.exists(os.path.join(out, "checkpoint.bin")):
        cmd += ["--restart", os.path.join(out, "checkpoint.bin")]
    print(" ".join(cmd), flush=True)
    r = subprocess.run(cmd, check=False, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(r.stdout, flush=True)
    return r


def pm(s, key, se, d=3):
    return f"{s[key]:.{d}g} ± {s[se]:.2g}" if key in s and se in s else "-"


def table(law):
    lines = ["| chamber [mm] | stroke [mm] | stationary | window [rev] | throughput [kg/h] | drive power [W] | "
             "specific [J/g] | plate power [W] | plate mean bar | opening mean / max [mm] | closed | "
             "pinches (share of dissipation) | largest pinch | wall [min] |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    KEEP = keep_dir(law)
    for nm, chamber, opening in POINTS[law]:
        f = os.path.join(KEEP, nm + ".json")
        failed = os.path.join(KEEP, nm + ".failed.txt")
        if not os.path.exists(f):
            why = f"**stopped**: {open(failed).read().strip()}" if os.path.exists(failed) else "not run yet"
            lines.append(f"| {chamber} | {opening} | {why} |" + " |" * 11)
            continue
        s = json.load(open(f))
        st, fs = s.get("stationarity", {}), s["feed_section"]
        pin = fs.get("pinches", {})
        lines.append(
            f"| {chamber} | {opening} | {'yes' if st.get('stationary') else '**no**'} | "
            f"{st.get('revolutions_in_window', 0)} | {pm(s, 'throughput_kg_per_h', 'throughput_std_error_kg_per_h')} | "
            f"{pm(s, 'drive_power_W', 'drive_power_std_error_W', 4)} | "
            f"{pm(s, 'specific_drive_power_J_per_g', 'specific_drive_power_std_error_J_per_g')} | "
            f"{s['power_by_partner_W'].get('outlet_plate', 0):.3g} | {fs.get('outlet_plate_pressure_mean_bar', 0):.2f} | "
            f"{fs.get('outlet_plate_opening_mean_mm', 0):.2f} / {fs.get('outlet_plate_opening_max_mm', 0):.2f} | "
            f"{100 * fs.get('outlet_plate_closed_fraction', 0):.0f} % | "
            f"{100 * pin.get('share_of_dissipation', 0):.1f} % | {100 * pin.get('max_fraction_of_radius', 0):.0f} % of R | "
            f"{s.get('wall_time_s', 0) / 60:.1f} |")
    return lines


def page():
    lines = ["# The plate's chamber length and gap (issue 19)", "",
             "Written by `validation/plate_chamber/run.py`. The reduced test stand (cases/quickstart.yaml: 4 mm "
             "PA6 spheres, 60 mm opening, 2 D of screw, 600 rpm, 36 bar by the plate), each point run until "
             "stationary from the compacted fill; window means ± their standard errors; wall times on one core "
             "of the shared 2-core machine beside a full-stand run. **Reduced**: the full stand's points cost "
             "hours each (test_stand.md), so the study is on the quickstart's machine.", ""]
    for law, what in (("tabor", "K1 = 6π R* Y (`contact.hysteretic_loading: tabor`, the cases' law now)"),
                      ("edem", "K1 = 5 R* Y (EDEM's, the study's first run, with the quickstart's 8 mm chamber "
                               "of then)")):
        lines += [f"## {what}", ""] + table(law) + [""]
    reading = os.path.join(ROOT, "validation/plate_chamber/reading.md")
    if os.path.exists(reading):
        lines += [open(reading).read().rstrip()]
    with open(os.path.join(REPORT, "plate_chamber.md"), "w") as out:
        out.write("\n".join(lines) + "\n")
    print("wrote", os.path.join(REPORT, "plate_chamber.md"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default=os.path.join(ROOT, "build/app/granutherm"))
    ap.add_argument("--work", default=os.path.join(ROOT, "out/validation/plate_chamber"))
    ap.add_argument("-j", default="1")
    ap.add_argument("--law", choices=LAWS, default="tabor", help="contact.hysteretic_loading of the points")
    ap.add_argument("--page", action="store_true", help="only write the page from the kept summaries")
    a = ap.parse_args()
    if not a.page:
        for nm, chamber, opening in POINTS[a.law]:
            run_point(a, nm, chamber, opening)
    page()
    return 0


if __name__ == "__main__":
    sys.exit(main())
