#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""granutherm's initial fill (frame 0 of run.h5) -> a LIGGGHTS data file (read_data, atom_style granular).

usage: fill_to_data.py RUN_DIR OUT.data [--density 1150] [--box xlo xhi ylo yhi zlo zhi]

RUN_DIR is the output folder of `granutherm run cases/test_stand_30mm.yaml -o RUN_DIR ...`; its first frame
(t = 0: the channel fill and the first flood-feed layer, before any step) has the positions, radii and
velocities of every sphere. All spheres become atom type 1 (the granule material; types 2 and 3 are the barrel and screw steels of
the meshes); ids are renumbered
1..N in granutherm's id order. Angular velocities are zero (granutherm's frames do not store them; the fill
is at rest anyway).
"""
import argparse
import os
import sys

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("out")
    ap.add_argument("--density", type=float, default=1150.0, help="kg/m^3 (materials.PA6.density)")
    ap.add_argument("--box", type=float, nargs=6, required=True, metavar=("XLO", "XHI", "YLO", "YHI", "ZLO", "ZHI"))
    a = ap.parse_args()
    try:
        import h5py
    except ImportError:
        raise SystemExit("fill_to_data.py: needs python3-h5py (apt-get install python3-h5py)")
    path = os.path.join(a.run_dir, "run.h5")
    if not os.path.exists(path):
        raise SystemExit(f"fill_to_data.py: no {path}")
    with h5py.File(path, "r") as f:
        idx = f["frame_index"]
        if idx["time"][0] != 0.0:
            raise SystemExit(f"fill_to_data.py: the first frame of {path} is at t = {idx['time'][0]}, not 0")
        frame = int(idx["index"][0])
    fpath = os.path.join(a.run_dir, "run.frames", f"{frame:06d}.h5")
    with h5py.File(fpath, "r") as f:
        g = f[f"frames/{frame:06d}"]
        if g.attrs["body_count"] != 0:
            raise SystemExit("fill_to_data.py: the frame has rigid bodies (pellets); only spheres are converted")
        s = g["spheres"]
        ids, x, r, v = s["id"][:], s["position"][:], s["radius"][:], s["velocity"][:]
    order = np.argsort(ids)
    x, r, v = x[order], r[order], v[order]
    lo, hi = np.array(a.box[0::2]), np.array(a.box[1::2])
    if np.any(x - r[:, None] < lo) or np.any(x + r[:, None] > hi):
        raise SystemExit("fill_to_data.py: a sphere lies outside the box given with --box")
    n = len(r)
    with open(a.out, "w") as f:
        f.write(f"LIGGGHTS data file: granutherm initial fill {fpath} (t = 0, {n} spheres)\n\n")
        f.write(f"{n} atoms\n3 atom types\n\n")
        for k, ax in enumerate("xyz"):
            f.write(f"{lo[k]:.9g} {hi[k]:.9g} {ax}lo {ax}hi\n")
        f.write("\nAtoms\n\n")
        for i in range(n):
            f.write(f"{i + 1} 1 {2.0 * r[i]:.12g} {a.density:.9g} {x[i, 0]:.12g} {x[i, 1]:.12g} {x[i, 2]:.12g}\n")
        f.write("\nVelocities\n\n")
        for i in range(n):
            f.write(f"{i + 1} {v[i, 0]:.12g} {v[i, 1]:.12g} {v[i, 2]:.12g} 0 0 0\n")
    print(f"fill_to_data: {n} spheres, radii {r.min()*1e3:.4f}-{r.max()*1e3:.4f} mm (mean {r.mean()*1e3:.4f}), "
          f"z {x[:, 2].min()*1e3:.2f}-{x[:, 2].max()*1e3:.2f} mm, |v| max {np.abs(v).max():.3g} m/s -> {a.out}")


if __name__ == "__main__":
    sys.exit(main())
