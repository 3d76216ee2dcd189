#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Plots of the heat in a feed-section run: the thermocouple readings over time (DEM run and, in mode
bridged, the bridge to the thermal steady state); the granule temperature and the heat sources along the
screw; the temperatures of the granules that left in the measurement window; and the enthalpy balance
beside where the heat goes (water bath and thermocouple answers in a text box).

Usage: /usr/bin/python3 post/plot_heat.py OUT
    (reads OUT/summary.json, OUT/run.h5, OUT/channel_temperature.csv, OUT/outlet_granules.csv and, in
    mode bridged, OUT/bridge_history.csv)
Writes OUT/thermocouple_history.png, OUT/channel_temperature.png, OUT/outlet_temperature_histogram.png and
OUT/heat_balance.png. A plot whose file or key is missing is skipped with a one-line message on stderr;
exit status 0 if at least one plot was written, 1 if none. Uses Debian's python3-h5py and
python3-matplotlib (Agg backend, no display needed).
"""
import csv
import json
import math
import os
import re
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

KELVIN = 273.15
LINESTYLES = ("-", "--", ":", "-.")


class Skip(Exception):
    """A plot cannot be drawn from what OUT holds (the message says why)."""


def number(text):
    """A CSV or JSON cell as a float: empty, 'nan' or unreadable cells become NaN."""
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def read_csv(path):
    """{column: [floats]} of a CSV file with a header row."""
    if not os.path.isfile(path):
        raise Skip(f"{path} not found")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise Skip(f"{path} has no rows")
    return {k: [number(r.get(k)) for r in rows] for k in rows[0] if k is not None}


def get(d, *keys):
    """d[k0][k1]... or None where a key is missing."""
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    return d


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def finite(values):
    return [v for v in values if is_number(v)]


def timeseries(out):
    """{column: array} of OUT/run.h5's time series, or None (found as post/read_run.py finds it)."""
    path = os.path.join(out, "run.h5")
    if not os.path.isfile(path):
        return None
    with h5py.File(path, "r") as h5:
        if "timeseries" not in h5:
            return None
        ts = h5["timeseries"]
        cols = ts.attrs.get("columns", "")
        cols = cols.decode() if isinstance(cols, bytes) else str(cols)
        cols = [c for c in cols.split(",") if c in ts] or list(ts.keys())
        return {c: ts[c][:] for c in cols}


def thermocouple_styles(names, s):
    """Colour by axial position, line style by depth (summary's thermocouples), else colour by name."""
    tcs = {t.get("name"): t for t in (get(s, "thermocouples") or []) if isinstance(t, dict)}
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    if names and all(n in tcs and is_number(tcs[n].get("z_m")) and is_number(tcs[n].get("depth_m"))
                     for n in names):
        zs = sorted({tcs[n]["z_m"] for n in names})
        ds = sorted({tcs[n]["depth_m"] for n in names})
        return {n: dict(color=colours[zs.index(tcs[n]["z_m"]) % len(colours)],
                        ls=LINESTYLES[ds.index(tcs[n]["depth_m"]) % len(LINESTYLES)],
                        label=f"{n} (z {tcs[n]['z_m'] * 1e3:.0f} mm, {tcs[n]['depth_m'] * 1e3:.0f} mm deep)")
                for n in names}
    return {n: dict(color=colours[i % len(colours)], ls="-", label=n) for i, n in enumerate(names)}


def thermocouple_history(out, s, ts):
    tc_dem = sorted(c for c in (ts or {}) if re.fullmatch(r"thermocouple_.+_K", c))
    means = {"granule_T_mean_K", "barrel_T_mean_K"} & set(ts or {})
    has_a = ts is not None and "time" in ts and bool(tc_dem or means)
    bridge_path = os.path.join(out, "bridge_history.csv")
    bridge = None
    if os.path.isfile(bridge_path):
        try:
            bridge = read_csv(bridge_path)
            if "time_s" not in bridge:
                raise Skip(f"{bridge_path} has no time_s column")
        except Skip as e:
            print(f"plot_heat.py: thermocouple_history.png: panel (b) left out: {e}", file=sys.stderr)
            bridge = None
    if not has_a and bridge is None:
        raise Skip(f"neither {out}/run.h5 with heat columns nor {bridge_path}")
    order = [t.get("name") for t in (get(s, "thermocouples") or []) if isinstance(t, dict)]
    rank = lambda n: (order.index(n) if n in order else len(order), n)  # noqa: E731
    tc_dem.sort(key=lambda c: rank(c[len("thermocouple_"):-2]))
    names = [c[len("thermocouple_"):-2] for c in tc_dem]
    tc_bridge = sorted((c for c in (bridge or {}) if c.endswith("_degC") and c != "outlet_T_degC"),
                       key=lambda c: rank(c[:-5]))
    names += [c[:-5] for c in tc_bridge if c[:-5] not in names]
    style = thermocouple_styles(names, s)

    panels = int(bool(has_a)) + int(bridge is not None)
    fig, ax = plt.subplots(panels, 1, figsize=(10.5, 4.2 * panels), squeeze=False)
    ax = list(ax[:, 0])
    if has_a:
        a = ax.pop(0)
        t = ts["time"]
        for c, n in zip(tc_dem, names):
            a.plot(t, ts[c] - KELVIN, lw=1.0, **style[n])
        if "granule_T_mean_K" in ts:
            a.plot(t, ts["granule_T_mean_K"] - KELVIN, color="k", lw=1.4, label="granules, mean")
        if "barrel_T_mean_K" in ts:
            a.plot(t, ts["barrel_T_mean_K"] - KELVIN, color="0.5", lw=1.4, ls="-.",
                   label="barrel steel, mean")
        if "measuring" in ts and (ts["measuring"] > 0.5).any():
            tm = t[ts["measuring"] > 0.5]
            a.axvspan(tm[0], tm[-1], color="0.9", zorder=0, label="measurement window")
        a.set_xlabel("time [s]")
        a.set_ylabel("temperature [degC]")
        a.set_title("(a) DEM run (run.h5)")
        a.legend(fontsize=7.5, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    if bridge is not None:
        a = ax.pop(0)
        t = [v / 60.0 for v in bridge["time_s"]]
        for c in tc_bridge:
            a.plot(t, bridge[c], lw=1.2, **style[c[:-5]])
        if "outlet_T_degC" in bridge:
            a.plot(t, bridge["outlet_T_degC"], color="k", lw=1.4, label="granules at the outlet")
        a.set_xlabel("time in the bridge [min]")
        a.set_ylabel("temperature [degC]")
        steady = get(s, "heat", "bridge", "steady")
        a.set_title("(b) bridge to the thermal steady state (bridge_history.csv)"
                    + ("" if steady is None else ", steady" if steady else ", NOT steady"))
        a.legend(fontsize=7.5, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.suptitle(f"{s.get('case', '')}: thermocouple readings")
    fig.tight_layout()
    path = os.path.join(out, "thermocouple_history.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def hopper_opening_end_m(out, s):
    """z of the downstream end of the hopper opening [m], or None where OUT does not say.

    summary.json does not carry it (yet); the fully resolved case (run.h5 /meta attribute case_yaml)
    does, as barrel.hopper_opening_length (the opening runs from z = 0, docs/feed-section.md)."""
    for keys in (("feed_section", "hopper_opening_end_m"), ("feed_section", "hopper_opening_length_m"),
                 ("barrel", "hopper_opening_length_m")):
        v = get(s, *keys)
        if is_number(v):
            return float(v)
    path = os.path.join(out, "run.h5")
    try:
        with h5py.File(path, "r") as h5:
            y = h5["meta"].attrs["case_yaml"]
    except (OSError, KeyError):
        return None
    y = y.decode() if isinstance(y, bytes) else str(y)
    m = re.search(r"^barrel:[ \t]*\n((?:[ \t]+.*\n?|[ \t]*\n)*)", y, re.M)
    if not m:
        return None
    m = re.search(r"^[ \t]+hopper_opening_length:[ \t]*([-+0-9.eE]+)[ \t]*(mm|cm|m)[ \t]*(#.*)?$",
                  m.group(1), re.M)
    if not m:
        return None
    return number(m.group(1)) * {"mm": 1e-3, "cm": 1e-2, "m": 1.0}[m.group(2)]


def channel_temperature(out, s):
    path = os.path.join(out, "channel_temperature.csv")
    d = read_csv(path)
    if "z_m" not in d:
        raise Skip(f"{path} has no z_m column")
    z = [v * 1e3 for v in d["z_m"]]
    fig, ax = plt.subplots(2, 1, figsize=(8, 7.5), sharex=True)
    drawn = 0
    for col, label, fmt in (("T_dem_degC", "granules, DEM window mean", "o-"),
                            ("T_wall_contacts_degC", "granules touching the bore (DEM window)", "s--"),
                            ("T_bridged_degC", "granules, bridged steady state", "^-")):
        if col in d and finite(d[col]):
            ax[0].plot(z, d[col], fmt, ms=3.5, label=label)
            drawn += 1
    if not drawn:
        raise Skip(f"{path} has no temperature column with numbers")
    tcs = [t for t in (get(s, "thermocouples") or [])
           if isinstance(t, dict) and is_number(t.get("z_m")) and is_number(t.get("T_degC"))]
    if tcs:
        mode = "bridged" if s.get("heat_mode") == "bridged" else "end of the DEM run"
        depth = [t.get("depth_m") if is_number(t.get("depth_m")) else None for t in tcs]
        for k, dep in enumerate(sorted(set(depth), key=lambda v: (v is None, v or 0.0))):
            sel = [t for t, d in zip(tcs, depth) if d == dep]
            ax[0].plot([t["z_m"] * 1e3 for t in sel], [t["T_degC"] for t in sel], ("x", "+", "1", "2")[k % 4],
                       color="k", ms=8, mew=1.5, ls="none", label="barrel thermocouples"
                       + (f", {dep * 1e3:.3g} mm deep" if dep is not None else "") + f" ({mode})")
    if is_number(s.get("granule_feed_T_degC")):
        ax[0].axhline(s["granule_feed_T_degC"], color="0.5", ls=":", lw=1, label="feed")
    ax[0].set_ylabel("temperature [degC]")
    ax[0].legend(fontsize=8, loc="upper left")
    for col, label in (("granule_heat_W", "into the granules"), ("barrel_heat_W", "into the barrel")):
        if col in d:
            ax[1].plot(z, d[col], "o-", ms=3.5, label=label)
    dz = sorted({round(b - a, 9) for a, b in zip(z, z[1:]) if b > a})
    ax[1].set_ylabel("frictional heat per slice [W]" + (f" ({dz[0]:.3g} mm slices)" if dz else ""))
    ax[1].set_xlabel("axial position z [mm] (0: closed end)")
    ax[1].legend(fontsize=8, loc="upper left")
    z_hop = hopper_opening_end_m(out, s)
    segs = get(s, "feed_section", "segments")
    z_out = get(segs[-1], "z_end_m") if isinstance(segs, list) and segs else None
    for a in ax:
        if is_number(z_hop):
            a.axvspan(0.0, z_hop * 1e3, color="0.93", zorder=0)
            a.axvline(z_hop * 1e3, color="0.4", lw=0.8)
        if is_number(z_out):
            a.axvline(z_out * 1e3, color="0.4", lw=0.8, ls="--")
    if is_number(z_hop):
        ax[1].text(0.5 * z_hop * 1e3, 0.5, "under the hopper opening", transform=ax[1].get_xaxis_transform(),
                   ha="center", va="center", fontsize=9, color="0.35")
    if is_number(z_out):
        ax[0].text(z_out * 1e3, 0.5, "outlet ", transform=ax[0].get_xaxis_transform(), ha="right",
                   fontsize=8, color="0.3", rotation=90, va="center")
    fig.suptitle(f"{s.get('case', '')}: granule temperature and heat sources along the screw")
    fig.tight_layout()
    path = os.path.join(out, "channel_temperature.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def outlet_histogram(out, s, ts):
    path = os.path.join(out, "outlet_granules.csv")
    d = read_csv(path)
    for col in ("time_s", "T_degC", "mass_kg"):
        if col not in d:
            raise Skip(f"{path} has no {col} column")
    t0 = get(s, "feed_section", "measure_after_s")
    if not is_number(t0):
        if ts is None or "measuring" not in ts or not (ts["measuring"] > 0.5).any():
            raise Skip("summary.json has no feed_section/measure_after_s (and run.h5 no measuring column)")
        t0 = float(ts["time"][ts["measuring"] > 0.5][0])
    rows = [(T, m) for t, T, m in zip(d["time_s"], d["T_degC"], d["mass_kg"])
            if t >= t0 and math.isfinite(T) and math.isfinite(m)]
    if not rows:
        raise Skip(f"no granule in {path} left after t = {t0:.4g} s")
    T = [r[0] for r in rows]
    M = sum(r[1] for r in rows)
    T_mean = sum(r[0] * r[1] for r in rows) / M if M > 0 else sum(T) / len(T)
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    ax.hist(T, bins=max(5, min(40, int(round(2 * len(T) ** 0.5)))), color="C0", alpha=0.75,
            edgecolor="white")
    ax.axvline(T_mean, color="C3", lw=2, label=f"mass-weighted mean {T_mean:.2f} degC")
    T_win = get(s, "heat", "dem_window", "granule_outlet_T_mean_degC")
    bridged = s.get("heat_mode") == "bridged"
    if bridged and is_number(T_win):
        ax.axvline(T_win, color="C1", lw=1.5, ls=":", label=f"DEM window, enthalpy mean {T_win:.2f} degC")
    T_sum = s.get("granule_outlet_T_mean_degC")
    if is_number(T_sum):
        what = "bridged steady state" if bridged else "summary outlet mean"
        ax.axvline(T_sum, color="k", lw=1.5, ls="--", label=f"{what} {T_sum:.2f} degC")
    T_feed = s.get("granule_feed_T_degC")
    if is_number(T_feed):
        ax.axvline(T_feed, color="C2", lw=1.5, ls="-.", label=f"feed {T_feed:.2f} degC")
    lo, hi = ax.get_xlim()
    ax.set_xlim(lo - 0.03 * (hi - lo), hi)
    ax.set_xlabel("granule temperature at the outlet [degC]")
    ax.set_ylabel("granules")
    ax.legend(fontsize=8)
    ax.set_title(f"{s.get('case', '')}: {len(T)} granules ({M * 1e3:.3g} g) left after t = {t0:.3g} s "
                 f"(measurement window)", fontsize=10)
    fig.tight_layout()
    path = os.path.join(out, "outlet_temperature_histogram.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def bars(a, d, labels, colours):
    keys = [k for k in labels if is_number(d.get(k))]
    vals = [d[k] for k in keys]
    b = a.bar([labels[k] for k in keys], vals, color=[colours.get(k, "C0") for k in keys])
    a.bar_label(b, labels=[f"{v:.3g}" for v in vals], fontsize=8, padding=2)
    a.axhline(0.0, color="k", lw=0.6)
    a.set_ylabel("heat flow [W]")
    a.tick_params(axis="x", rotation=30, labelsize=8)
    lo, hi = min(vals + [0.0]), max(vals + [0.0])
    if hi > lo:
        a.set_ylim(lo - 0.12 * (hi - lo), hi + 0.12 * (hi - lo))
    return len(keys)


def heat_balance(out, s):
    if not s:
        raise Skip("summary.json missing or empty")
    eb = get(s, "enthalpy_balance_W")
    flows = get(s, "heat", "bridge")
    flows_title = "where the heat goes: bridged steady state"
    flow_labels = {"granule_sources_W": "granule\nsources", "barrel_sources_W": "barrel\nsources",
                   "coolant_heat_flow_W": "coolant", "ambient_heat_flow_W": "ambient",
                   "stream_enthalpy_flow_W": "granule\nstream"}
    if not isinstance(flows, dict):
        flows = get(s, "heat", "dem_window")
        flows_title = "where the heat goes: DEM window"
        flow_labels = {"bore_heat_flow_W": "into the\nbore", "coolant_heat_flow_W": "coolant",
                       "ambient_heat_flow_W": "ambient", "barrel_storage_W": "barrel\nstorage",
                       "granule_storage_W": "granule\nstorage", "outlet_enthalpy_flow_W": "granule\noutflow"}
    panels = [p for p in (("balance", eb), ("flows", flows)) if isinstance(p[1], dict)]
    if not panels:
        raise Skip("summary.json has neither enthalpy_balance_W nor heat/bridge (heat/dem_window)")
    fig, ax = plt.subplots(1, len(panels), figsize=(5.2 * len(panels) + 0.5, 6.6), squeeze=False)
    drawn = 0
    for a, (kind, d) in zip(ax[0], panels):
        if kind == "balance":
            drawn += bars(a, d, {"m_dot_dh": "m_dot dh\n(granules)", "pressure_work": "pressure\nwork",
                                 "W_diss": "W_diss\n(drive)", "Q_dot": "Q_dot\n(+ into\ngranules)",
                                 "granule_storage": "granule\nstorage", "residual": "residual"},
                          {"m_dot_dh": "C3", "pressure_work": "C3", "W_diss": "C0", "Q_dot": "C0",
                           "granule_storage": "0.5", "residual": "0.3"})
            rel = d.get("residual_rel")
            title = "enthalpy balance: m_dot dh + pressure work = W_diss + Q_dot"
            if is_number(rel):
                title += f"\nresidual {rel * 100:.2g} % of W_diss"
            a.set_title(title, fontsize=10)
        else:
            drawn += bars(a, d, flow_labels, {"granule_sources_W": "C1", "barrel_sources_W": "C1",
                                              "barrel_storage_W": "0.5", "granule_storage_W": "0.5"})
            a.set_title(flows_title, fontsize=10)
            kinds = [("C1", "frictional heat (sources)", ("granule_sources_W", "barrel_sources_W")),
                     ("C0", "heat flows out", ("coolant_heat_flow_W", "ambient_heat_flow_W",
                                               "stream_enthalpy_flow_W", "bore_heat_flow_W",
                                               "outlet_enthalpy_flow_W")),
                     ("0.5", "storage", ("barrel_storage_W", "granule_storage_W"))]
            handles = [Patch(color=c, label=lab) for c, lab, keys in kinds
                       if any(is_number(d.get(k)) for k in keys)]
            a.legend(handles=handles, fontsize=8, loc="upper center")
    if not drawn:
        plt.close(fig)
        raise Skip("summary.json's enthalpy_balance_W and heat flows hold no numbers")
    notes = []
    T_mix = get(s, "water_bath", "T_mix_degC")
    if is_number(T_mix):
        more = []
        T_w0, m_w = get(s, "water_bath", "T_water0_degC"), get(s, "water_bath", "water_kg")
        m_g, t_c = get(s, "water_bath", "granule_mass_kg"), get(s, "water_bath", "collect_s")
        if is_number(T_w0):
            more.append(f"water from {T_w0:.4g} degC" + (f", {m_w:.4g} kg" if is_number(m_w) else ""))
        if is_number(m_g):
            more.append(f"{m_g * 1e3:.4g} g granules" + (f" in {t_c:.3g} s" if is_number(t_c) else ""))
        notes.append(f"water bath: T_mix {T_mix:.3f} degC" + (f" ({'; '.join(more)})" if more else ""))
    tcs = [t for t in (get(s, "thermocouples") or []) if isinstance(t, dict) and is_number(t.get("T_degC"))]
    if tcs:
        notes.append("thermocouples:")
        for t in tcs:
            line = f"  {t.get('name', '?')}: {t['T_degC']:.2f} degC"
            if is_number(t.get("z_m")) and is_number(t.get("depth_m")):
                line += f"  (z {t['z_m'] * 1e3:.0f} mm, {t['depth_m'] * 1e3:.0f} mm deep)"
            notes.append(line)
    if notes:
        fig.text(0.01, 0.01, "\n".join(notes), ha="left", va="bottom", fontsize=8, family="monospace",
                 bbox=dict(boxstyle="round", fc="white", ec="0.6"))
    fig.suptitle(f"{s.get('case', '')}: heat balance (heat mode {s.get('heat_mode', '?')})")
    fig.tight_layout(rect=(0, min(0.45, 0.03 * len(notes) + 0.02) if notes else 0, 1, 1))
    path = os.path.join(out, "heat_balance.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(argv):
    if len(argv) != 2:
        print(__doc__)
        return 2
    out = argv[1]
    s = {}
    try:
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
        if not isinstance(s, dict):
            raise ValueError("not a JSON object")
    except (OSError, ValueError) as e:
        print(f"plot_heat.py: {out}/summary.json unreadable ({e}); plotting what the other files hold",
              file=sys.stderr)
        s = {}
    try:
        ts = timeseries(out)
    except (OSError, KeyError, ValueError) as e:
        print(f"plot_heat.py: {out}/run.h5 unreadable ({e})", file=sys.stderr)
        ts = None
    paths = []
    for name, plot in (("thermocouple_history.png", lambda: thermocouple_history(out, s, ts)),
                       ("channel_temperature.png", lambda: channel_temperature(out, s)),
                       ("outlet_temperature_histogram.png", lambda: outlet_histogram(out, s, ts)),
                       ("heat_balance.png", lambda: heat_balance(out, s))):
        try:
            paths.append(plot())
        except Skip as e:
            print(f"plot_heat.py: {name} skipped: {e}", file=sys.stderr)
        except Exception as e:  # never crash on odd data: say which plot and why, go on with the others
            print(f"plot_heat.py: {name} skipped: {type(e).__name__}: {e}", file=sys.stderr)
        finally:
            plt.close("all")
    for p in paths:
        print(f"plot: {p}")
    return 0 if paths else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
