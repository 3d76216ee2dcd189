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

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import lammps_data  # noqa: E402 (bench/lammps_data.py)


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
    lo, hi = lammps_data.check_in_box(x, r, a.box, "fill_to_data.py")
    n = len(r)
    lammps_data.write_data(a.out, f"granutherm initial fill {fpath} (t = 0, {n} spheres)", lo, hi, r, a.density, x, v,
                           digits=12)
    print(f"fill_to_data: {n} spheres, radii {r.min()*1e3:.4f}-{r.max()*1e3:.4f} mm (mean {r.mean()*1e3:.4f}), "
          f"z {x[:, 2].min()*1e3:.2f}-{x[:, 2].max()*1e3:.2f} mm, |v| max {np.abs(v).max():.3g} m/s -> {a.out}")


if __name__ == "__main__":
    sys.exit(main())
