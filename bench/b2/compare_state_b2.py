#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Do both codes see a similar B2 state? granutherm frames (run.h5) against a LIGGGHTS dump (dump.b2) at the
same step.

usage: compare_state_b2.py STEP --gt RUN_DIR [--gt RUN_DIR ...] --liggghts DUMP

Per set: spheres, translational kinetic energy, mean v_z of the granules upstream of the outlet zone
(conveying: > 0 toward the outlet), granules in the outlet zone and their mean v_z, sphere-sphere contacts
counted from the positions (centre distance < r_i + r_j) and the coordination number 2 x contacts / spheres,
granules touching the bore (rho + r > R_b - 25 um) and the root (rho - r < R_s + 25 um), and the mean
circumferential velocity v_theta of the granules in the barrel upstream of the zone (the screw turns
at -15.7 rad/s about +z: dragged granules have v_theta < 0). The geometry numbers are the test
stand's (cases/test_stand_30mm.yaml): R_b = 15.1 mm, R_s = 9.5 mm, zone 236.85-266.85 mm.
"""
import argparse
import os
import sys

import numpy as np

R_B, R_S, Z_OUT, L_ZONE, RHO = 0.0151, 0.0095, 0.270 - 0.00315, 0.030, 1150.0


def stats(x, r, v, m):
    out = {"spheres": len(r), "kinetic_J": 0.5 * float(np.sum(m * np.sum(v * v, axis=1)))}
    zone = (x[:, 2] >= Z_OUT - L_ZONE) & (x[:, 2] < Z_OUT)
    up = x[:, 2] < Z_OUT - L_ZONE
    out["vz_upstream_mm_s"] = 1e3 * float(v[up, 2].mean())
    out["in_zone"] = int(zone.sum())
    out["vz_zone_mm_s"] = 1e3 * float(v[zone, 2].mean()) if zone.any() else float("nan")
    # sphere-sphere contacts from the positions: cells of 2 r_max
    cell = 2.0 * r.max()
    keys = np.floor(x / cell).astype(np.int64)
    table = {}
    for i, k in enumerate(map(tuple, keys)):
        table.setdefault(k, []).append(i)
    pairs = 0
    for i in range(len(r)):
        kx, ky, kz = keys[i]
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for j in table.get((kx + dx, ky + dy, kz + dz), ()):
                        if j > i and np.linalg.norm(x[i] - x[j]) < r[i] + r[j]:
                            pairs += 1
    out["contacts"] = pairs
    out["coordination"] = 2.0 * pairs / len(r)
    rho = np.hypot(x[:, 0], x[:, 1])
    inside = rho < R_B  # in the barrel (not in the hopper above the window)
    tol = 25e-6  # the STL meshes' largest deviation (make_stl.py)
    out["touch_bore"] = int(np.sum(inside & (rho + r > R_B - tol)))
    out["touch_root"] = int(np.sum(rho - r < R_S + tol))
    # the screw turns at omega = -15.7 rad/s about +z: granules dragged along show v_theta < 0
    vth = (x[:, 0] * v[:, 1] - x[:, 1] * v[:, 0]) / np.maximum(rho, 1e-9)
    out["vtheta_barrel_mm_s"] = 1e3 * float(vth[inside & up].mean())
    return out


def read_gt(run_dir, step):
    import h5py
    with h5py.File(os.path.join(run_dir, "run.h5"), "r") as f:
        steps = list(f["frame_index/step"][:])
        if step not in steps:
            raise SystemExit(f"compare_state_b2.py: {run_dir} has no frame at step {step} (has {steps})")
        k = int(f["frame_index/index"][steps.index(step)])
    with h5py.File(os.path.join(run_dir, "run.frames", f"{k:06d}.h5"), "r") as f:
        s = f[f"frames/{k:06d}/spheres"]
        x, r, v = s["position"][:], s["radius"][:], s["velocity"][:]
    return x, r, v, RHO * 4.0 / 3.0 * np.pi * r ** 3


def read_dump(path, step):
    with open(path) as f:
        lines = f.read().split("\n")
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP") and int(lines[i + 1]) == step:
            n = int(lines[i + 3])
            cols = lines[i + 8].split()[2:]
            a = np.array([l.split() for l in lines[i + 9:i + 9 + n]], float)
            c = {k: a[:, j] for j, k in enumerate(cols)}
            x = np.stack([c["x"], c["y"], c["z"]], axis=1)
            v = np.stack([c["vx"], c["vy"], c["vz"]], axis=1)
            return x, c["radius"], v, c["mass"]
        i += 1
    raise SystemExit(f"compare_state_b2.py: {path} has no step {step}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("step", type=int)
    ap.add_argument("--gt", action="append", default=[])
    ap.add_argument("--liggghts")
    a = ap.parse_args()
    sets = [(f"granutherm {d}", read_gt(d, a.step)) for d in a.gt]
    if a.liggghts:
        sets.append((f"liggghts {a.liggghts}", read_dump(a.liggghts, a.step)))
    for name, s in sets:
        st = stats(*s)
        print(f"step {a.step} {name}: " + ", ".join(
            f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}" for k, v in st.items()))


if __name__ == "__main__":
    sys.exit(main())
