#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Do both codes see the same B3 state? granutherm frames (run.h5) against LIGGGHTS dumps (dump.b3).

usage: compare_state_b3.py [--gt RUN_DIR[:first|last|STEP] ...] [--liggghts DUMP:STEP ...] [--label TEXT ...]

Per set: spheres; translational and rotational kinetic energy (rotational where the set has angular
velocities: LIGGGHTS dumps, not granutherm frames); sphere-sphere contacts counted from the positions (centre
distance < r_i + r_j), the coordination number Z = 2 x contacts / spheres and the mean and largest overlap of
those contacts; granules touching the bore (rho + r > R_b) and the root (rho - r < R_s), i.e. pressed
into the analytic surfaces, and the same within 25 um of them (the STL chords lie up to 12 / 21 um inside the
analytic surfaces, so a granule on a LIGGGHTS mesh may sit that far from them); the solid fraction of three stretches of the channel (sphere volume with the centre in the stretch and
inside the bore, over the channel's volume there: cross-section 387.6 mm^2 less nothing for the flight's
end); the mean axial velocity upstream of the outlet zone and the granules past the outlet plane. The
geometry numbers are the test stand's (cases/test_stand_30mm.yaml): R_b = 15.1 mm, R_s = 9.5 mm, hopper
opening 0-90 mm, outlet zone 236.85-266.85 mm, channel cross-section 387.6 mm^2 (`granutherm check`).
"""
import argparse
import os
import sys

import numpy as np

R_B, R_S, Z_OUT, L_ZONE, L_OPEN, A_CH, RHO = 0.0151, 0.0095, 0.270 - 0.00315, 0.030, 0.090, 387.6e-6, 1150.0
TOL = 25e-6  # the STL meshes' largest deviation is 21 um (bench/b2/make_stl.py)
STRETCHES = [("under the opening", 0.0, L_OPEN), ("after it", L_OPEN, Z_OUT - L_ZONE),
             ("outlet zone", Z_OUT - L_ZONE, Z_OUT)]


def contacts(x, r):
    """Touching pairs from the positions: a cell list of 2 r_max, vectorised per neighbouring cell offset."""
    cell = 2.0 * r.max()
    keys = np.floor((x - x.min(axis=0)) / cell).astype(np.int64)
    dims = keys.max(axis=0) + 3
    lin = ((keys[:, 0] + 1) * dims[1] + keys[:, 1] + 1) * dims[2] + keys[:, 2] + 1
    order = np.argsort(lin, kind="stable")
    lin_sorted = lin[order]
    overlaps = []
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            for dz in (-1, 0, 1):
                nb = lin + (dx * dims[1] + dy) * dims[2] + dz
                lo = np.searchsorted(lin_sorted, nb, side="left")
                hi = np.searchsorted(lin_sorted, nb, side="right")
                counts = hi - lo
                i = np.repeat(np.arange(len(r)), counts)
                starts = np.repeat(lo, counts)
                offs = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
                j = order[starts + offs]
                keep = j > i
                i, j = i[keep], j[keep]
                d = np.linalg.norm(x[i] - x[j], axis=1)
                ov = r[i] + r[j] - d
                overlaps.append(ov[ov > 0.0])
    return np.concatenate(overlaps)


def stats(x, r, v, w, m):
    out = {"spheres": len(r), "E_kin_mJ": 0.5e3 * float(np.sum(m * np.sum(v * v, axis=1)))}
    if w is not None:
        inertia = 0.4 * m * r * r
        out["E_rot_mJ"] = 0.5e3 * float(np.sum(inertia * np.sum(w * w, axis=1)))
    ov = contacts(x, r)
    out["contacts"] = len(ov)
    out["Z"] = 2.0 * len(ov) / len(r)
    out["overlap_mean_um"] = 1e6 * float(ov.mean()) if len(ov) else 0.0
    out["overlap_max_um"] = 1e6 * float(ov.max()) if len(ov) else 0.0
    rho = np.hypot(x[:, 0], x[:, 1])
    inside = rho < R_B
    out["bore"] = int(np.sum(inside & (rho + r > R_B)))
    out["bore_25um"] = int(np.sum(inside & (rho + r > R_B - TOL)))
    out["root"] = int(np.sum(rho - r < R_S))
    out["root_25um"] = int(np.sum(rho - r < R_S + TOL))
    vol = 4.0 / 3.0 * np.pi * r ** 3
    for name, z0, z1 in STRETCHES:
        sel = inside & (x[:, 2] >= z0) & (x[:, 2] < z1)
        out[f"phi {name}"] = float(vol[sel].sum() / (A_CH * (z1 - z0)))
    up = x[:, 2] < Z_OUT - L_ZONE
    out["vz_up_mm_s"] = 1e3 * float(v[up, 2].mean())
    out["past_outlet"] = int(np.sum(x[:, 2] >= Z_OUT))
    return out


def read_gt(spec):
    import h5py
    run_dir, _, which = spec.partition(":")
    which = which or "last"
    with h5py.File(os.path.join(run_dir, "run.h5"), "r") as f:
        steps = [int(s) for s in f["frame_index/step"][:]]
        index = [int(k) for k in f["frame_index/index"][:]]
    if which == "first":
        k = int(np.argmin(steps))
    elif which == "last":
        k = int(np.argmax(steps))
    else:
        if int(which) not in steps:
            raise SystemExit(f"compare_state_b3.py: {run_dir} has no frame at step {which} (has {steps})")
        k = steps.index(int(which))
    frame = index[k]
    with h5py.File(os.path.join(run_dir, "run.frames", f"{frame:06d}.h5"), "r") as f:
        s = f[f"frames/{frame:06d}/spheres"]
        x, r, v = s["position"][:], s["radius"][:], s["velocity"][:]
    return f"step {steps[k]}", (x, r, v, None, RHO * 4.0 / 3.0 * np.pi * r ** 3)


def read_dump(spec):
    path, _, step = spec.rpartition(":")
    step = int(step)
    with open(path) as f:
        lines = f.read().split("\n")
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP") and int(lines[i + 1]) == step:
            n = int(lines[i + 3])
            cols = lines[i + 8].split()[2:]
            a = np.array([ln.split() for ln in lines[i + 9:i + 9 + n]], float)
            c = {k: a[:, j] for j, k in enumerate(cols)}
            x = np.stack([c["x"], c["y"], c["z"]], axis=1)
            v = np.stack([c["vx"], c["vy"], c["vz"]], axis=1)
            w = np.stack([c["omegax"], c["omegay"], c["omegaz"]], axis=1) if "omegax" in c else None
            return f"step {step}", (x, c["radius"], v, w, c["mass"])
        i += 1
    raise SystemExit(f"compare_state_b3.py: {path} has no step {step}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--gt", action="append", default=[], help="RUN_DIR[:first|last|STEP] (default last)")
    ap.add_argument("--liggghts", action="append", default=[], help="DUMP:STEP")
    ap.add_argument("--label", action="append", default=[], help="a name per set, in the order given (--gt first)")
    a = ap.parse_args()
    sets = [("granutherm", *read_gt(s)) for s in a.gt] + [("liggghts", *read_dump(s)) for s in a.liggghts]
    for k, (code, where, data) in enumerate(sets):
        label = a.label[k] if k < len(a.label) else f"{code} {where}"
        st = stats(*data)
        print(f"{label} ({code}, {where}): " + ", ".join(
            f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}" for k, v in st.items()))


if __name__ == "__main__":
    sys.exit(main())
