#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Validation study: the full 30 mm test stand (cases/test_stand_30mm.yaml) at steady state, issue 19.

Six operating points, 36, 100 and 164 bar x 150 and 640 rpm, each run until stationary
(feed_run.until: stationary: the window opens once 4 revolutions are steady, the run stops once the window
is steady with standard errors below 3 %; docs/feed-section.md#run-until-stationary). The first point starts
from the case's compacted fill; each later one starts from the nearest finished point (`--start-from`,
docs/restart.md#warm-start; distance in log pressure and speed). Also at 36 bar and 150 rpm the seed's EDEM
force field, `back_pressure_by: zone` with `zone_force: limited` and `full`, each from a fresh start (another
outlet is another machine: no warm start across it).

Resumable: a point with a summary is done; a point with a checkpoint and no summary (killed) continues with
`--restart`. Each finished point's summary.json is copied to validation/report/test_stand/NAME.json (small),
from which the page validation/report/test_stand.md and test_stand.png are written; `--page` writes them
from those copies alone, without running anything.

Usage: /usr/bin/python3 validation/test_stand/run.py [--bin build/app/granutherm] [-j 2]
       [--work out/validation/test_stand] [--only p36_n150,...] [--page] [--progress] [--dry-run]
--progress (beside a running study): keeps the revolutions so far of points still running, from their
run.h5, as test_stand/NAME.progress.csv, and writes the page with them.
Cost: measured per point on the page (wall time); the first fresh start is the largest.
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CASE = os.path.join(ROOT, "cases/test_stand_30mm.yaml")
REPORT = os.path.join(ROOT, "validation/report")
KEEP = os.path.join(REPORT, "test_stand")

PLATE = [(p, n) for n in (150, 640) for p in (36, 100, 164)]
ZONES = ["limited", "full"]


def name(p, n, outlet="plate"):
    return f"p{p}_n{n}" + ("" if outlet == "plate" else f"_zone_{outlet}")


def sets(p, n, outlet="plate"):
    s = [f"outlet.back_pressure={p} bar", f"screw.speed={n} rpm"]
    if outlet != "plate":
        s += ["outlet.back_pressure_by=zone", f"outlet.zone_force={outlet}"]
    return s


def nearest_finished(p, n, work):
    best, dist = None, math.inf
    for q, m in PLATE:
        if (q, m) == (p, n) or not os.path.exists(os.path.join(work, name(q, m), "summary.json")):
            continue
        d = (math.log(p / q)) ** 2 + ((n - m) / 490.0) ** 2
        if d < dist:
            best, dist = (q, m), d
    return best


def run_point(a, p, n, outlet):
    out = os.path.join(a.work, name(p, n, outlet))
    if os.path.exists(os.path.join(out, "summary.json")):
        return out
    cmd = [a.bin, "run", CASE, "-o", out, "-j", a.j, "-q"]
    for s in sets(p, n, outlet):
        cmd += ["--set", s]
    if os.path.exists(os.path.join(out, "checkpoint.bin")):
        cmd += ["--restart", os.path.join(out, "checkpoint.bin")]
    elif outlet == "plate" and (src := nearest_finished(p, n, a.work)):
        cmd += ["--start-from", os.path.join(a.work, name(*src), "checkpoint.bin")]
    print(" ".join(cmd), flush=True)
    if a.dry_run:
        return None
    subprocess.run(cmd, check=False)
    if os.path.exists(os.path.join(out, "summary.json")):
        os.makedirs(KEEP, exist_ok=True)
        shutil.copy(os.path.join(out, "summary.json"), os.path.join(KEEP, name(p, n, outlet) + ".json"))
    return out


# runs of an earlier version of the case, kept on the page for what they showed
SUPERSEDED = {"p36_n150_chamber8_edem": "the case's first plate: an 8 mm chamber and EDEM's K1 = 5 R* Y; stopped at "
                                        "3.85 s when the case moved to a 1.5 mm chamber and the plastic K1 = 6 pi "
                                        "R* Y, validation/report/plate_chamber.md"}

# the case's granules: 3 mm PA6 spheres (nominal mass for the progress of unfinished points)
GRANULE_KG = 1150.0 * 4.0 / 3.0 * math.pi * 1.5e-3 ** 3
MEASURE_AFTER_S = 0.8


def keep_progress(work, p, n, outlet="plate"):
    """A point still running (a checkpoint, no summary): its revolutions so far from run.h5's time series, kept
    as validation/report/test_stand/NAME.progress.csv (small) for the page."""
    out = os.path.join(work, name(p, n, outlet))
    h5 = os.path.join(out, "run.h5")
    if os.path.exists(os.path.join(out, "summary.json")) or not os.path.exists(h5):
        return
    import h5py
    with h5py.File(h5, "r") as f:
        g = f["timeseries"]
        t, left, held = g["time"][:], g["granules_left"][:], g["granules"][:]
        torque, work_j = g["torque_Nm"][:], g["drive_work_J"][:]
    t_rev = 60.0 / n
    rows, k = [], 0
    while MEASURE_AFTER_S + (k + 1) * t_rev <= t[-1]:
        a = int(t.searchsorted(MEASURE_AFTER_S + k * t_rev))
        b = int(t.searchsorted(MEASURE_AFTER_S + (k + 1) * t_rev))
        rows.append((t[b], (left[b] - left[a]) * GRANULE_KG / (t[b] - t[a]) * 3600.0, torque[a:b].mean(),
                     (work_j[b] - work_j[a]) / (t[b] - t[a]), int(held[b])))
        k += 1
    os.makedirs(KEEP, exist_ok=True)
    with open(os.path.join(KEEP, name(p, n, outlet) + ".progress.csv"), "w") as f:
        f.write("t_end_s,throughput_kg_per_h,torque_Nm,drive_power_W,granules\n")
        for r in rows:
            f.write(f"{r[0]:.4f},{r[1]:.2f},{r[2]:.3f},{r[3]:.1f},{r[4]}\n")


def progress_lines():
    """The page's section on points still running."""
    lines = []
    for f in sorted(os.listdir(KEEP)) if os.path.isdir(KEEP) else []:
        if not f.endswith(".progress.csv") or os.path.exists(os.path.join(KEEP, f[:-13] + ".json")):
            continue
        rows = [r.split(",") for r in open(os.path.join(KEEP, f)).read().split("\n")[1:] if r]
        if not rows:
            continue
        current = f[:-13] in [name(p, n) for p, n in PLATE] + [name(36, 150, z) for z in ZONES]
        state = "still running" if current else f"stopped and superseded ({SUPERSEDED.get(f[:-13], '')})"
        lines += ["", f"### {f[:-13]}: {state}, reached t = {float(rows[-1][0]):.2f} s",
                  "", "Whole revolutions from measure_after on, from run.h5's time series (throughput from the "
                  "granule count and the nominal 3 mm granule mass; not the run's own verdict, which comes "
                  "with its summary).", "",
                  "| revolution ends [s] | throughput [kg/h] | torque [N m] | drive power [W] | granules in |",
                  "|---|---|---|---|---|"] + [f"| {r[0]} | {r[1]} | {r[2]} | {r[3]} | {r[4]} |" for r in rows]
    return (["", "## Points still running"] + lines) if lines else []


def sanity(s):
    """docs/physics/sanity-bounds.md#how-the-code-checks-them: the bounds a point breaks (empty: none)."""
    out = []
    def check(what, ok):
        if not ok:
            out.append(what)
    eb, bath = s.get("enthalpy_balance_W", {}), s.get("water_bath", {})
    if "granule_outlet_T_mean_degC" in s:
        dT = s["granule_outlet_T_mean_degC"] - s["granule_feed_T_degC"]
        check(f"heating {dT:.1f} K outside 1-40 K", 1.0 <= dT <= 40.0)
    if eb:
        check("m_dot dh >= W_diss - pressure work", eb["m_dot_dh"] < eb["W_diss"] - eb["pressure_work"])
        check("Q_dot >= 0 with a cooled barrel", eb["Q_dot"] < 0.0)
        check(f"enthalpy balance {100 * eb['residual_rel']:.2f} % beyond 1 %", abs(eb["residual_rel"]) <= 0.01)
    if bath:
        rise = bath["T_mix_degC"] - bath["T_water0_degC"]
        check(f"bath rise {rise:.2f} K outside 0-2 K", 0.0 < rise < 2.0)
    led = s.get("energy_ledger_J", {}).get("residual_rel", 0.0)
    check(f"energy ledger {led:.1e} beyond 1e-3", abs(led) <= 1e-3)
    check(f"torque {s['torque_Nm']:.3g} N m outside 10-500", 10.0 <= s["torque_Nm"] <= 500.0)
    check(f"drive power {s['drive_power_W']:.4g} W outside 1-15 kW", 1e3 <= s["drive_power_W"] <= 15e3)
    check(f"throughput {s['throughput_kg_per_h']:.3g} kg/h outside 10-100", 10.0 <= s["throughput_kg_per_h"] <= 100.0)
    return out


def fmt_se(s, key, se_key, scale=1.0, digits=3):
    if key not in s:
        return "-"
    v = s[key] * scale
    return f"{v:.{digits}g} ± {s[se_key] * scale:.2g}" if se_key in s else f"{v:.{digits}g}"


PARTNERS = ("barrel", "screw_root", "screw_flight", "granule", "outlet_plate")


def plots(done, path):
    """test_stand.png: (a) the power split by partner, (b) the thermocouple profiles, (c) T_mix against screw
    speed for each back pressure. `done`: [(label, p, n, summary)] of the finished points."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.6))
    # (a) stacked bars, one per point
    bottom = [0.0] * len(done)
    for k in PARTNERS:
        h = [s.get("power_by_partner_W", {}).get(k, 0.0) for _, _, _, s in done]
        ax[0].bar(range(len(done)), h, bottom=bottom, label=k.replace("_", " "))
        bottom = [b + x for b, x in zip(bottom, h)]
    err = [s.get("drive_power_std_error_W", 0.0) for _, _, _, s in done]
    ax[0].errorbar(range(len(done)), bottom, yerr=err, fmt="none", ecolor="k", capsize=3)
    ax[0].set_xticks(range(len(done)), [lb for lb, _, _, _ in done], rotation=30, ha="right", fontsize=8)
    ax[0].set_ylabel("dissipated power [W]")
    ax[0].set_title("(a) power by partner (bar: drive power's s.e.)")
    ax[0].legend(fontsize=7)
    # (b) thermocouple readings along the barrel, both depths
    for lb, _, _, s in done:
        tcs = s.get("thermocouples", [])
        for depth, style in ((min((t["depth_m"] for t in tcs), default=0), "-o"),
                             (max((t["depth_m"] for t in tcs), default=0), "--s")):
            pts = sorted((t["z_m"] * 1e3, t["T_degC"]) for t in tcs if t["depth_m"] == depth)
            if pts:
                ax[1].plot([z for z, _ in pts], [T for _, T in pts], style, ms=4,
                           label=f"{lb}, {depth * 1e3:.0f} mm deep")
    ax[1].set_xlabel("z [mm]")
    ax[1].set_ylabel("thermocouple [degC]")
    ax[1].set_title("(b) thermocouples")
    ax[1].legend(fontsize=6)
    # (c) T_mix against speed, one line per back pressure (plate points)
    for p in sorted({p for _, p, _, s in done}):
        pts = sorted((n, s["water_bath"]["T_mix_degC"]) for lb, q, n, s in done
                     if q == p and "water_bath" in s and "zone" not in lb)
        if pts:
            ax[2].plot([n for n, _ in pts], [T for _, T in pts], "-o", label=f"{p} bar")
    ax[2].set_xlabel("screw speed [rpm]")
    ax[2].set_ylabel("T_mix [degC]")
    ax[2].set_title("(c) water-bath mixing temperature")
    ax[2].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def page():
    rows = []
    for p, n in PLATE:
        rows.append((name(p, n), p, n, "plate"))
    for z in ZONES:
        rows.append((name(36, 150, z), 36, 150, f"zone {z}"))
    lines = ["# The full 30 mm test stand at steady state (issue 19)", "",
             "Written by `validation/test_stand/run.py` from the summaries in validation/report/test_stand/. "
             "Every number is a window mean with its standard error (revolutions as batch means); "
             "**stationary** says whether the window passed every criterion of docs/feed-section.md#run-until-"
             "stationary. A point not yet run says so.", "",
             "| point | outlet | stationary | window [rev] | ended by | throughput [kg/h] | torque [N m] | "
             "drive power [W] | specific [J/g] | block flow [kg/h, W] | wall time [min] | sanity bounds "
             "(docs/physics/sanity-bounds.md; the issue's targets: ledger 1e-3, balance 1 %) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    split_lines, heat_lines, done = [], [], []
    for nm, p, n, outlet in rows:
        f = os.path.join(KEEP, nm + ".json")
        if not os.path.exists(f):
            lines.append(f"| {p} bar, {n} rpm | {outlet} | not run yet | | | | | | | | | |")
            continue
        s = json.load(open(f))
        done.append((f"{p} bar, {n} rpm" + ("" if outlet == "plate" else f", {outlet}"), p, n, s))
        st = s.get("stationarity", {})
        bf = s.get("block_flow", {})
        bft = (f"{bf['throughput_kg_per_h']:.3g}, {bf['drive_power_W']:.3g}" if bf.get("can_build_pressure")
               else "stalls")
        lines.append(
            f"| {p} bar, {n} rpm | {outlet} | {'yes' if st.get('stationary') else '**no**'} | "
            f"{st.get('revolutions_in_window', 0)} | {st.get('ended_by', '-')} | "
            f"{fmt_se(s, 'throughput_kg_per_h', 'throughput_std_error_kg_per_h')} | "
            f"{fmt_se(s, 'torque_Nm', 'torque_std_error_Nm')} | {fmt_se(s, 'drive_power_W', 'drive_power_std_error_W')} | "
            f"{fmt_se(s, 'specific_drive_power_J_per_g', 'specific_drive_power_std_error_J_per_g')} | {bft} | "
            f"{s.get('wall_time_s', 0) / 60:.1f} | {'; '.join(sanity(s)) or 'all within'} |")
        part = s.get("power_by_partner_W", {})
        split_lines.append(f"| {p} bar, {n} rpm, {outlet} | " + " | ".join(
            f"{part.get(k, 0):.3g}" for k in PARTNERS) + " |")
        if "thermocouples" in s:
            tcs = ", ".join(f"{t['name']} {t['T_degC']:.2f}" for t in s["thermocouples"])
            eb = s.get("enthalpy_balance_W", {})
            heat_lines.append(
                f"| {p} bar, {n} rpm, {outlet} | {tcs} | {s.get('barrel_heat_flow_W', 0):.3g} / "
                f"{s.get('barrel_heat_flow_thermocouples_W', 0):.3g} | {s.get('granule_outlet_T_mean_degC', 0):.2f} | "
                f"{s.get('water_bath', {}).get('T_mix_degC', 0):.3f} | {100 * eb.get('residual_rel', 0):.2f} % |")
    lines += ["", "## Power by partner [W]", "", "| point | barrel | screw root | screw flight | granule | plate |",
              "|---|---|---|---|---|---|"] + split_lines
    lines += ["", "## Heat", "", "| point | thermocouples [degC] | barrel heat flow, model / 3 pairs [W] | "
              "granule outlet [degC] | T_mix [degC] | enthalpy balance residual |", "|---|---|---|---|---|---|"] + heat_lines
    lines += progress_lines()
    os.makedirs(REPORT, exist_ok=True)
    if done:
        plots(done, os.path.join(REPORT, "test_stand.png"))
        lines += ["", "![power split, thermocouples, T_mix](test_stand.png)"]
    with open(os.path.join(REPORT, "test_stand.md"), "w") as out:
        out.write("\n".join(lines) + "\n")
    print("wrote", os.path.join(REPORT, "test_stand.md"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default=os.path.join(ROOT, "build/app/granutherm"))
    ap.add_argument("--work", default=os.path.join(ROOT, "out/validation/test_stand"))
    ap.add_argument("-j", default="2")
    ap.add_argument("--only", default="", help="comma-separated point names (p36_n150, p36_n150_zone_full, ...)")
    ap.add_argument("--page", action="store_true", help="only write the page from the kept summaries")
    ap.add_argument("--dry-run", action="store_true")
    ap.add_argument("--progress", action="store_true",
                    help="run nothing: keep the revolutions so far of points still running, write the page")
    a = ap.parse_args()
    if a.progress:
        for p, n in PLATE:
            keep_progress(a.work, p, n)
        for z in ZONES:
            keep_progress(a.work, 36, 150, z)
    elif not a.page:
        only = set(x for x in a.only.split(",") if x)
        for p, n in PLATE:
            if not only or name(p, n) in only:
                run_point(a, p, n, "plate")
        for z in ZONES:
            if not only or name(36, 150, z) in only:
                run_point(a, 36, 150, z)
    page()
    return 0


if __name__ == "__main__":
    sys.exit(main())
