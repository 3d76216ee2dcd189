#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Validation: round against slightly elliptical pellets in the screw (seed paper, VALIDATION section).

The seed study's simulated HDPE cylinders (spheres on the axis, round section) under-predicted the measured
drive power; the paper's explanation is that round cylinders "unroll easily against each other", while the
real granules' "slightly elliptical cross-section ... inhibits the tendency to roll". This study runs the same
reduced 30 mm feed section twice, identical except the pellet shape (validation/pellet_shape/round.yaml,
elliptical.yaml: L/D 1, a/b = 1.25, equal pellet volume and mass), and checks the seed's direction:

  - drive power: elliptical >= round, by more than the runs' noise;
  - specific drive power: elliptical >= round, by more than the noise;
  - rolling share of the dissipation (power_by_mechanism_W.rolling / total): elliptical < round, by more than
    the noise;
  - the pellets' mean angular speed (feed_section.granule_angular_speed_mean_rad_s, the direct measure of
    rolling): elliptical < round, by more than the noise.

A difference smaller than twice its standard error is "not resolved" and counts as FAIL. The noise comes from
the run itself: each run is stopped at the quarters of its measurement window and continued from its
checkpoint (bit-identical continuation, docs/restart.md), so every summary quantity is known per quarter;
the standard error of a window mean is std(quarters)/2 (4 batch means), and for torque and throughput at
least that of the summary's own stationarity bins. Validity checks: both runs convey, their throughput is
stationary, the ledger closes to 1e-3, the pellet volumes agree (exact geometry).

Usage: /usr/bin/python3 validation/pellet_shape/run.py [--bin build/app/granutherm] [--out DIR] [--work DIR]
       [--reuse]   (--reuse: keep the finished quarters in --work, continue an interrupted run from its checkpoint)
Writes DIR/pellet_shape.md and pellet_shape.png; exit 0 pass, 1 fail.
Cost: about 11 minutes on one core (measured 10.6: round 2.4, elliptical 8.3; the elliptical pellet has 10
spheres against 2 and a smaller time step).
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import yaml  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HERE = os.path.join(ROOT, "validation", "pellet_shape")
SHAPES = ("round", "elliptical")
QUARTERS = 4
MECH = ("tangential_slip", "normal_hysteresis", "rolling", "damping")
PARTNERS = ("barrel", "screw_root", "screw_flight", "granule", "end_plate", "hopper")


def length_m(q):
    v, u = str(q).split()
    return float(v) * {"m": 1.0, "mm": 1e-3, "um": 1e-6}[u]


def time_s(q):
    v, u = str(q).split()
    return float(v) * {"s": 1.0, "ms": 1e-3}[u]


def pellet_volume(g):
    """True-solid volume of the case's mean pellet (docs/multisphere.md, Templates)."""
    d = length_m(g["diameter"])
    L = g["length_ratio"] * d
    if g["shape"] == "cylinder":
        return math.pi * d * d / 4.0 * L
    if g["shape"] == "elliptical_cylinder":
        b = d / 2.0
        return math.pi * g["aspect_ratio"] * b * b * L
    raise ValueError(g["shape"])


def run_case(binary, case, out, duration, measure_after, reuse, extra):
    """Run `case` to the quarters of its window, continuing from the checkpoint; keep each stage's summary."""
    stages = [measure_after + (duration - measure_after) * (k + 1) / QUARTERS for k in range(QUARTERS)]
    done = [os.path.join(out, f"summary_q{k + 1}.json") for k in range(QUARTERS)]
    ckpt = os.path.join(out, "checkpoint.bin")
    if not reuse and os.path.isdir(out):
        shutil.rmtree(out)
    os.makedirs(out, exist_ok=True)
    for k, t in enumerate(stages):
        if reuse and os.path.exists(done[k]):
            print(f"reusing {done[k]}", flush=True)
            continue
        # with --reuse an interrupted run continues from its checkpoint (bit-identical, docs/restart.md)
        cmd = [binary, "run", case, "-o", out, "-j", "1", "-q", "--set", f"feed_run.duration={t:.6g} s"] + extra
        if os.path.exists(ckpt) and (k > 0 or reuse):
            cmd += ["--restart", ckpt]
        print(" ".join(cmd), flush=True)
        t0 = time.time()
        subprocess.run(cmd, check=True)
        s = json.load(open(os.path.join(out, "summary.json")))
        s["stage_wall_s"] = time.time() - t0
        with open(done[k], "w") as f:
            json.dump(s, f, indent=1)
    return [json.load(open(p)) for p in done]


def quantities(s):
    """The window means of one summary (rates and means over [measure_after, duration])."""
    mech = s["power_by_mechanism_W"]
    part = s["power_by_partner_W"]
    fs = s["feed_section"]
    q = {"P": s["drive_power_W"], "M": s["torque_Nm"], "mdot": s["throughput_kg_per_h"],
         "zone_F": fs["outlet_zone_force_mean_N"],
         # the granules' mean |omega| (a mean over the samples, weighted by window like the rates)
         "spin": fs.get("granule_angular_speed_mean_rad_s", float("nan"))}
    for k in MECH:
        q["mech_" + k] = mech.get(k, 0.0)
    for k in PARTNERS:
        q["part_" + k] = part.get(k, 0.0)
    return q


def derived(q):
    tot = sum(q["mech_" + k] for k in MECH)
    q["diss"] = tot
    q["J_g"] = q["P"] / (q["mdot"] / 3.6) if q["mdot"] > 0 else float("nan")   # W / (g/s)
    q["roll_share"] = q["mech_rolling"] / tot if tot > 0 else float("nan")
    q["slip_share"] = q["mech_tangential_slip"] / tot if tot > 0 else float("nan")
    screw = q["part_screw_root"] + q["part_screw_flight"]
    q["barrel_share"] = q["part_barrel"] / tot if tot > 0 else float("nan")
    q["screw_share"] = screw / tot if tot > 0 else float("nan")
    q["granule_share"] = q["part_granule"] / tot if tot > 0 else float("nan")
    return q


def analyse(stages):
    """Window means (the last stage) and the four quarters' values from the cumulative stage summaries."""
    w = [st["feed_section"]["window_s"] for st in stages]
    cum = [quantities(st) for st in stages]
    quarters = []
    for k in range(QUARTERS):
        if k == 0:
            q = dict(cum[0])
        else:
            dw = w[k] - w[k - 1]
            q = {key: (cum[k][key] * w[k] - cum[k - 1][key] * w[k - 1]) / dw for key in cum[k]}
        quarters.append(derived(q))
    full = derived(dict(cum[-1]))
    se = {}
    for key in full:
        vals = [qq[key] for qq in quarters]
        if any(math.isnan(v) for v in vals):
            se[key] = float("nan")
            continue
        m = sum(vals) / len(vals)
        se[key] = math.sqrt(sum((v - m) ** 2 for v in vals) / (len(vals) - 1) / len(vals))
    last = stages[-1]
    fs = last["feed_section"]
    # the summary's own bins (stationarity test): SE(difference of halves) = 2 SE(window mean) for m = 2h bins
    se_bins_M = fs["torque_stationarity_Nm"]["difference_std_error"] / 2.0
    se_bins_mdot = fs["throughput_stationarity_kg_per_h"]["difference_std_error"] / 2.0
    se["M"] = max(se["M"], se_bins_M)
    se["P"] = max(se["P"], se_bins_M * 2.0 * math.pi * last["screw_speed_rpm"] / 60.0)
    se["mdot"] = max(se["mdot"], se_bins_mdot)
    if full["mdot"] > 0:
        rel = math.hypot(se["P"] / full["P"], se["mdot"] / full["mdot"])
        se["J_g"] = max(se["J_g"], rel * full["J_g"]) if not math.isnan(se["J_g"]) else rel * full["J_g"]
    return full, quarters, se


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default=os.path.join(ROOT, "build/app/granutherm"))
    ap.add_argument("--out", default=os.path.join(ROOT, "validation/report"))
    ap.add_argument("--work", default=os.path.join(ROOT, "out/validation/pellet_shape"))
    ap.add_argument("--reuse", action="store_true", help="reuse the finished stages in --work; continue an interrupted run from its checkpoint")
    ap.add_argument("--duration", type=float, help="override feed_run.duration [s] (a quick look, not the study)")
    ap.add_argument("--measure-after", type=float, help="override feed_run.measure_after [s] (with --duration)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)

    cases = {sh: os.path.join(HERE, f"{sh}.yaml") for sh in SHAPES}
    docs = {sh: yaml.safe_load(open(cases[sh])) for sh in SHAPES}
    # the two cases must differ in the pellet shape only (and the case name)
    strip = {sh: {k: v for k, v in docs[sh].items() if k not in ("granules", "case")} for sh in SHAPES}
    same_rest = strip["round"] == strip["elliptical"]
    g = {sh: docs[sh]["granules"] for sh in SHAPES}
    same_granule_keys = all(g["round"][k] == g["elliptical"][k]
                            for k in ("material", "length_ratio", "diameter_sd", "diameter_limit"))
    vol = {sh: pellet_volume(g[sh]) for sh in SHAPES}
    vol_rel = vol["elliptical"] / vol["round"] - 1.0
    fr = docs["round"]["feed_run"]
    duration, measure_after = time_s(fr["duration"]), time_s(fr["measure_after"])
    if a.duration:
        duration = a.duration
        measure_after = a.measure_after if a.measure_after is not None else measure_after

    t_start = time.time()
    res = {}
    for sh in reversed(SHAPES):   # the elliptical run first: it is the one that may not convey
        extra = ["--set", f"feed_run.measure_after={measure_after:.6g} s"] if a.duration else []
        stages = run_case(a.bin, cases[sh], os.path.join(a.work, sh), duration, measure_after, a.reuse, extra)
        full, quarters, se = analyse(stages)
        res[sh] = {"stages": stages, "full": full, "q": quarters, "se": se, "s": stages[-1],
                   "wall": sum(st["wall_time_s"] for st in stages)}
    elapsed = time.time() - t_start

    R, E = res["round"], res["elliptical"]

    def diff(key):
        d = E["full"][key] - R["full"][key]
        se = math.hypot(E["se"][key], R["se"][key])
        return d, se

    checks = []

    def direction(name, key, sign):
        d, se = diff(key)
        resolved = abs(d) > 2.0 * se
        right = sign * d > 0
        if resolved and right:
            verdict = "PASS"
        elif not resolved:
            verdict = "FAIL (not resolved)"
        else:
            verdict = "FAIL (opposite direction)"
        checks.append((name, f"{d:+.4g} ± {se:.2g} (1 SE)",
                       f"{'> 0' if sign > 0 else '< 0'}, \\|Δ\\| > 2 SE", verdict))

    s_r, s_e = R["s"], E["s"]
    conv = all(res[sh]["s"]["throughput_kg_per_h"] > 0 for sh in SHAPES)
    stat = all(res[sh]["s"]["feed_section"]["throughput_stationarity_kg_per_h"]["stationary"] for sh in SHAPES)
    ledger = max(abs(res[sh]["s"]["energy_ledger_J"]["residual_rel"]) for sh in SHAPES)
    checks.append(("the cases differ in the pellet shape only", "yes" if same_rest and same_granule_keys else "no",
                   "yes", "PASS" if same_rest and same_granule_keys else "FAIL"))
    checks.append(("pellet volume elliptical / round − 1 (true solid)", f"{vol_rel:+.1e}", "\\|x\\| < 1e-3",
                   "PASS" if abs(vol_rel) < 1e-3 else "FAIL"))
    checks.append(("both runs convey (throughput > 0 in the window)",
                   f"{s_r['throughput_kg_per_h']:.3g} / {s_e['throughput_kg_per_h']:.3g} kg/h", "> 0",
                   "PASS" if conv else "FAIL"))
    checks.append(("both throughputs stationary (summary's test)",
                   f"{stat}", "True", "PASS" if stat else "FAIL"))
    checks.append(("energy ledger \\|residual\\| / drive work", f"{ledger:.1e}", "< 1e-3",
                   "PASS" if ledger < 1e-3 else "FAIL"))
    direction("drive power elliptical − round [W]", "P", +1)
    direction("specific drive power elliptical − round [J/g]", "J_g", +1)
    direction("rolling share of the dissipation elliptical − round", "roll_share", -1)
    direction("mean angular speed of the pellets elliptical − round [rad/s]", "spin", -1)
    ok = all(c[3] == "PASS" for c in checks)

    # ---------------------------------------------------------------------------------------------------
    # plot: torque against time (both runs), quarter values of drive power and rolling share
    import h5py  # noqa: E402 (Debian's python3-h5py, as post/plot_feed.py)
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
    for sh, col in zip(SHAPES, ("C0", "C3")):
        with h5py.File(os.path.join(a.work, sh, "run.h5"), "r") as f:
            t = f["timeseries/time"][:]
            m = f["timeseries/torque_Nm"][:]
        nb = 20
        tb = [t[i:i + nb].mean() for i in range(0, len(t) - nb + 1, nb)]
        mb = [m[i:i + nb].mean() for i in range(0, len(m) - nb + 1, nb)]
        ax[0].plot(tb, mb, "-", color=col, label=f"{sh} (20 ms means)")
    ax[0].axvline(measure_after, color="k", ls=":", lw=1)
    ax[0].set_xlabel("time [s]")
    ax[0].set_ylabel("screw torque [N m]")
    ax[0].legend(fontsize=8)
    for j, (key, lab) in enumerate((("P", "drive power [W]"), ("roll_share", "rolling share of dissipation"))):
        for i, (sh, col) in enumerate(zip(SHAPES, ("C0", "C3"))):
            r = res[sh]
            xs = [k + 1 + (i - 0.5) * 0.15 for k in range(QUARTERS)]
            ax[j + 1].plot(xs, [qq[key] for qq in r["q"]], "o", color=col, label=f"{sh}: quarters")
            ax[j + 1].errorbar([QUARTERS + 1 + (i - 0.5) * 0.15], [r["full"][key]], yerr=[2 * r["se"][key]],
                               fmt="s", color=col, capsize=4, label=f"{sh}: window ± 2 SE")
        ax[j + 1].set_xticks(list(range(1, QUARTERS + 2)))
        ax[j + 1].set_xticklabels([f"Q{k + 1}" for k in range(QUARTERS)] + ["window"])
        ax[j + 1].set_ylabel(lab)
        ax[j + 1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "pellet_shape.png"), dpi=100)
    plt.close(fig)

    # ---------------------------------------------------------------------------------------------------
    def row(label, key, fmt=".4g", scale=1.0):
        cells = []
        for sh in SHAPES:
            v, se = res[sh]["full"][key] * scale, res[sh]["se"][key] * scale
            cells.append(f"{v:{fmt}} ± {se:.2g}")
        d, se = diff(key)
        return f"| {label} | {cells[0]} | {cells[1]} | {d * scale:+{fmt}} ± {se * scale:.2g} |"

    def plain(label, fn):
        return f"| {label} | {fn(R)} | {fn(E)} | |"

    dP = E["full"]["P"] - R["full"]["P"]
    d_edge = (E["full"]["part_hopper"] + E["full"]["part_screw_flight"]
              - R["full"]["part_hopper"] - R["full"]["part_screw_flight"])
    d_gg = E["full"]["part_granule"] - R["full"]["part_granule"]
    ov = {sh: res[sh]["s"]["feed_section"]["large_overlaps"]["max_fraction_of_radius"] for sh in SHAPES}
    pinch_note = bool(ov["elliptical"] > 0.3 and ov["round"] <= 0.3 and dP and d_edge / dP > 0.5)
    gr, ge = g["round"], g["elliptical"]
    chk = subprocess.run([a.bin, "check", cases["elliptical"]], capture_output=True, text=True).stdout
    envelope = next((ln.strip() for ln in chk.splitlines() if "deviation of the sphere envelope" in ln),
                    "envelope deviation not printed")
    envelope = envelope.replace("cross-section", "").strip()
    pb = docs["round"]["outlet"]["back_pressure"]
    lines = [
        "# Pellet shape: round against slightly elliptical cylinders in the screw", "",
        f"Study `pellet_shape` (validation). **Result: {'PASS' if ok else 'FAIL'}** "
        f"({sum(c[3] == 'PASS' for c in checks)} of {len(checks)} checks pass)."
        + (" The drive-power difference is carried mostly by pinching at the hopper opening's edge, not by "
           "the rolling of the pellets (see *What the drive-power difference is made of*)." if pinch_note else ""),
        "",
        "## Expected behaviour and source", "",
        "Seed paper, VALIDATION: the simulated cylindrical HDPE points under-predict the measured drive power "
        "because the simulated cylinders (spheres on the axis, round section) \"can unroll easily against each "
        "other\", while the real granules' \"slightly elliptical cross-section area ... inhibits the tendency to "
        "roll\". Expected direction here: elliptical pellets roll less, so their drive power and specific drive "
        "power are at least the round ones', and the rolling share of the dissipation is lower. A difference "
        "counts only when it exceeds twice its standard error; otherwise the check says *not resolved* and "
        "fails.", "",
        "## Set-up", "",
        f"Cases `validation/pellet_shape/round.yaml` and `elliptical.yaml` (their header says what is reduced "
        f"and why), identical except `granules` (checked below): the 30 mm screw, h = 5.5 mm, square pitch, "
        f"{docs['round']['screw']['speed']}, a {docs['round']['barrel']['hopper_opening_length']} hopper opening "
        f"and {docs['round']['barrel']['length_after_hopper']} of screw after it, back pressure {pb} on a "
        f"{docs['round']['outlet']['zone_length']} outlet zone, PA6-like materials of the seed table (barrel "
        f"friction 0.4, screw 0.1, internal 0.5, rolling 0.01), hysteretic law; {fr['duration']} simulated, "
        f"measured after {fr['measure_after']}.", "",
        f"- round: `cylinder`, d = {gr['diameter']}, L/D = {gr['length_ratio']} "
        f"({s_r['granules']['spheres_per_granule']} spheres per pellet, time step {s_r['time_step_s']:.3g} s);",
        f"- elliptical: `elliptical_cylinder`, a/b = {ge['aspect_ratio']}, minor axis 2b = {ge['diameter']} "
        f"chosen for the round pellet's volume (π a b L = π d² L/4 with L = L/D · 2b), L/D = "
        f"{ge['length_ratio']} on the minor axis (major axis 2a = {2 * ge['aspect_ratio'] * length_m(ge['diameter']) * 1e3 / 2:.3g} mm), "
        f"{s_e['granules']['spheres_per_granule']} spheres per pellet (`granutherm check`: {envelope}), time step "
        f"{s_e['time_step_s']:.3g} s.", "",
        "Noise: each run is stopped at the end of each quarter of the window and continued from its checkpoint "
        "(bit-identical continuation); every quantity is known per quarter, SE = std(quarters)/2; for torque, "
        "drive power and throughput at least the SE of the summary's stationarity bins; for the specific drive "
        "power at least the combination of those of power and throughput.", "",
        "## Checks", "",
        "| check | measured | expected | result |", "|---|---|---|---|"]
    for c in checks:
        lines.append(f"| {c[0]} | {c[1]} | {c[2]} | {c[3]} |")
    failed = [c[0] for c in checks if c[3] != "PASS"]
    if failed:
        lines += ["", "**Failed:** " + "; ".join(failed) + "."]
    lines += ["", "## Results (window means ± 1 SE)", "",
              "| quantity | round | elliptical | elliptical − round |", "|---|---|---|---|",
              row("drive power [W]", "P"),
              plain("drive power from torque [W]", lambda r: f"{r['s']['drive_power_from_torque_W']:.4g}"),
              row("torque [N m]", "M"),
              row("throughput [kg/h]", "mdot", ".3g"),
              plain("throughput halves [kg/h] (stationary?)", lambda r: "{:.3g} / {:.3g} ({})".format(
                  r['s']['feed_section']['throughput_stationarity_kg_per_h']['first_half'],
                  r['s']['feed_section']['throughput_stationarity_kg_per_h']['second_half'],
                  r['s']['feed_section']['throughput_stationarity_kg_per_h']['stationary'])),
              plain("torque halves [N m] (stationary?)", lambda r: "{:.3g} / {:.3g} ({})".format(
                  r['s']['feed_section']['torque_stationarity_Nm']['first_half'],
                  r['s']['feed_section']['torque_stationarity_Nm']['second_half'],
                  r['s']['feed_section']['torque_stationarity_Nm']['stationary'])),
              row("specific drive power [J/g]", "J_g"),
              row("dissipation, total [W]", "diss"),
              row("dissipation at the barrel [W]", "part_barrel"),
              row("dissipation at the screw flight [W]", "part_screw_flight"),
              row("dissipation at the hopper walls and edges [W]", "part_hopper"),
              row("dissipation granule-granule [W]", "part_granule"),
              row("barrel share of the dissipation", "barrel_share", ".3f"),
              row("screw share (root + flight)", "screw_share", ".3f"),
              row("granule-granule share", "granule_share", ".3f"),
              row("tangential-slip share", "slip_share", ".3f"),
              row("rolling share (rolling-resistance dissipation)", "roll_share", ".4f"),
              row("mean angular speed of the pellets [rad/s]", "spin", ".4g"),
              plain("zone force applied / set", lambda r: "{:.2f} ({:.3g} of {:.3g} N)".format(
                  r['s']['feed_section']['outlet_zone_force_mean_N'] / r['s']['feed_section']['outlet_zone_force_set_N'],
                  r['s']['feed_section']['outlet_zone_force_mean_N'], r['s']['feed_section']['outlet_zone_force_set_N'])),
              plain("energy ledger residual / drive work", lambda r: f"{r['s']['energy_ledger_J']['residual_rel']:.1e}"),
              plain("pellets in the machine at the end / left in the run", lambda r: "{} / {}".format(
                  r['s']['granules']['count'], r['s']['granules']['left'])),
              plain("largest overlap / radius beyond 0.3 (0: none) [contact-steps beyond 0.3]", lambda r: "{:.2f} [{:.0f}]".format(
                  r['s']['feed_section']['large_overlaps']['max_fraction_of_radius'],
                  r['s']['feed_section']['large_overlaps']['contact_steps'])),
              plain("wall time [s] (the 4 stages, one core)", lambda r: f"{r['wall']:.0f}"),
              plain("DEM particle-steps per s", lambda r: f"{r['s']['feed_section']['dem_particle_steps_per_s']:.3g}"),
              "", "Power split in W (window means):", "",
              "| partner or mechanism | round | elliptical |", "|---|---|---|"]
    for k in PARTNERS:
        lines.append(f"| {k} | {R['full']['part_' + k]:.4g} | {E['full']['part_' + k]:.4g} |")
    for k in MECH:
        lines.append(f"| mechanism: {k} | {R['full']['mech_' + k]:.4g} | {E['full']['mech_' + k]:.4g} |")
    lines += ["", "Per quarter of the window (drive power W, throughput kg/h, specific drive power J/g, rolling "
              "share):", "", "| quarter | round P | round kg/h | round J/g | round rolling | elliptical P | "
              "elliptical kg/h | elliptical J/g | elliptical rolling |", "|---|---|---|---|---|---|---|---|---|"]
    for k in range(QUARTERS):
        r, e = R["q"][k], E["q"][k]
        lines.append(f"| Q{k + 1} | {r['P']:.4g} | {r['mdot']:.3g} | {r['J_g']:.3g} | {r['roll_share']:.4f} | "
                     f"{e['P']:.4g} | {e['mdot']:.3g} | {e['J_g']:.3g} | {e['roll_share']:.4f} |")
    lines += ["", "## What the drive-power difference is made of", "",
              f"Of the drive-power difference elliptical − round ({dP:+.3g} W), the hopper walls and the screw "
              f"flight take {d_edge:+.3g} W ({100 * d_edge / dP if dP else float('nan'):.0f} %), the granule-"
              f"granule contacts {d_gg:+.3g} W ({100 * d_gg / dP if dP else float('nan'):.0f} %). Largest overlap "
              f"beyond 0.3 of the radius (0: none): round {ov['round']:.2f}, elliptical {ov['elliptical']:.2f}"
              + (" — the elliptical pellets are squeezed between the flight and the downstream edge of the hopper "
                 "opening (overlap guard at 0.8; the exploration runs that stopped on the guard at 0.3 and 0.45 had the "
                 "pellet at z = 17.7 mm under the window, against the flight, the opening's edge at 20 mm), and "
                 "that pinching, not the rolling of the pellets, carries most "
                 "of the difference: a drive-power PASS here does not show the seed's mechanism."
                 if pinch_note else "."), ""]
    lines += ["## Notes", "",
              "- Two rolling indicators: the rolling-resistance (CDT) dissipation, μ_r-weighted relative rotation "
              "at the contacts, and the pellets' mean angular speed |ω| in the bore "
              "(feed_section.granule_angular_speed_mean_rad_s, a mean over the contact samples; it counts any "
              "rotation, tumbling as well as rolling). The frames carry no angular velocity.",
              "- The elliptical pellet's sphere union is 0.91 of its true volume against 0.96 for the round one "
              "(docs/multisphere.md): mass and inertia are those of the true solid for both, the contact "
              "geometry that of the union.",
              f"- The back pressure ({pb}) is far below the seed's 36-164 bar: see the case header for what was "
              "tried. The comparison is therefore one of a nearly pressureless conveying regime, not of the "
              "seed's operating window.",
              "- Multi-sphere contacts count once per sphere pair (docs/multisphere.md): an elliptical pellet "
              "(5 spheres per layer) touches a neighbour at more sphere pairs than a round one (1 per layer), so "
              "its rolling-resistance and contact dissipation are not those of one smooth contact.",
              "- `large overlaps` are pellets squeezed between the flight and the downstream edge of the hopper "
              "opening (a real edge would cut them); their dissipation counts like any other and lands mostly in "
              "the hopper and screw_flight partners.",
              f"- Wall time of this invocation: {elapsed / 60:.1f} min"
              + (" (--reuse: quarters already in --work, and the part of a run before its checkpoint, are not "
                 "counted; the table's wall times are those of the stages that ran)." if a.reuse else
                 " (both runs from scratch)."),
              "", "![torque, drive power and rolling share](pellet_shape.png)", ""]
    with open(os.path.join(a.out, "pellet_shape.md"), "w") as f:
        f.write("\n".join(lines))
    print("\n".join(lines))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
