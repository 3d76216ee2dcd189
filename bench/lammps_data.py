# SPDX-License-Identifier: MIT
"""LIGGGHTS data files of granutherm spheres (bench/b2/fill_to_data.py, bench/b3/state_to_data.py): atom style
sphere (id type diameter density x y z), 3 atom types (1 the granules; 2 and 3 the meshes' steels), velocities
with angular velocities."""
import numpy as np


def check_in_box(x, r, box, who):
    """The box (xlo xhi ylo yhi zlo zhi) as two arrays; stops when a sphere lies outside it."""
    lo, hi = np.array(box[0::2]), np.array(box[1::2])
    if np.any(x - r[:, None] < lo) or np.any(x + r[:, None] > hi):
        raise SystemExit(f"{who}: a sphere lies outside the box given with --box")
    return lo, hi


def write_data(path, title, lo, hi, r, density, x, v, w=None, digits=17):
    """Writes the data file; w None: zero angular velocities (written as 0). `digits` significant digits."""
    n = len(r)
    g = f".{digits}g"
    with open(path, "w") as f:
        f.write(f"LIGGGHTS data file: {title}\n\n")
        f.write(f"{n} atoms\n3 atom types\n\n")
        for k, ax in enumerate("xyz"):
            f.write(f"{lo[k]:.9g} {hi[k]:.9g} {ax}lo {ax}hi\n")
        f.write("\nAtoms\n\n")
        for i in range(n):
            f.write(f"{i + 1} 1 {2.0 * r[i]:{g}} {density:.9g} {x[i, 0]:{g}} {x[i, 1]:{g}} {x[i, 2]:{g}}\n")
        f.write("\nVelocities\n\n")
        for i in range(n):
            spin = "0 0 0" if w is None else f"{w[i, 0]:{g}} {w[i, 1]:{g}} {w[i, 2]:{g}}"
            f.write(f"{i + 1} {v[i, 0]:{g}} {v[i, 1]:{g}} {v[i, 2]:{g}} {spin}\n")
