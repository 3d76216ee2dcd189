#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""granutherm's filled state (the last frame of run.h5) -> a LIGGGHTS data file (read_data, atom_style granular).

usage: state_to_data.py RUN_DIR OUT.data --box XLO XHI YLO YHI ZLO ZHI [--density 1150] [--no-omega]
                        [--phase-file OUT.phase] [--rpm 150]

RUN_DIR is the output folder of `granutherm run cases/test_stand_30mm.yaml -o RUN_DIR ...` (bench/b3/prepare_b3.sh
makes it). Its last frame is the run's end state, written right after the end checkpoint: positions, radii and
velocities of every sphere. All spheres become atom type 1 (the granule material; types 2 and 3 are the barrel
and screw steels of the meshes); ids are renumbered 1..N in granutherm's id order.

Angular velocities: granutherm's frames do not store them, but RUN_DIR/checkpoint.bin holds the same state with
every particle array. They are read from its System part ("GTDEMSYS", format version 6 or 7 of
dem/src/system_checkpoint.cpp: the PART section's id, material, radius, mass, inv_mass, inertia, inv_inertia, x,
v, omega) and used only when its ids, radii, positions and velocities are bitwise those of the frame. Otherwise
(another format version, another state) the script stops, unless --no-omega is given: then they are zero.
Contact history (tangential and rolling springs) is not carried over: LIGGGHTS has no input for it.

--phase-file writes the screw's turn at the state's time t, in degrees about -z (granutherm's omega = -2 pi N
about +z from phase 0 at t = 0): 360 x frac(N t). in.b3 turns the screw mesh by it when reading it.
"""
import argparse
import os
import struct
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import lammps_data  # noqa: E402 (bench/lammps_data.py)

SYSTEM_MAGIC = b"GTDEMSYS"
SYSTEM_VERSIONS = (6, 7)  # 7 changed CASE, ANLY and MISC (the guards, the pinches), not SIZE or PART


def last_frame(run_dir):
    import h5py
    path = os.path.join(run_dir, "run.h5")
    if not os.path.exists(path):
        raise SystemExit(f"state_to_data.py: no {path}")
    with h5py.File(path, "r") as f:
        idx = f["frame_index"]
        k = int(np.argmax(idx["step"][:]))
        frame, step, time = int(idx["index"][k]), int(idx["step"][k]), float(idx["time"][k])
    fpath = os.path.join(run_dir, "run.frames", f"{frame:06d}.h5")
    with h5py.File(fpath, "r") as f:
        g = f[f"frames/{frame:06d}"]
        if g.attrs["body_count"] != 0:
            raise SystemExit("state_to_data.py: the frame has rigid bodies (pellets); only spheres are converted")
        s = g["spheres"]
        ids, x, r, v = s["id"][:], s["position"][:], s["radius"][:], s["velocity"][:]
    return fpath, step, time, ids, x, r, v


class Cursor:
    def __init__(self, data, pos):
        self.d, self.p = data, pos

    def take(self, n):
        if self.p + n > len(self.d):
            raise ValueError("the checkpoint ends inside the PART section")
        b = self.d[self.p:self.p + n]
        self.p += n
        return b

    def u64(self):
        return struct.unpack("<Q", self.take(8))[0]

    def vec(self, n, dtype, width):
        count = self.u64()
        if count != n:
            raise ValueError(f"a PART vector has {count} elements, the SIZE section {n} particles")
        return np.frombuffer(self.take(count * width * np.dtype(dtype).itemsize), dtype).reshape(n, width)


def checkpoint_particles(path):
    """The particle arrays of the System part of a feed checkpoint (little-endian x86-64 layout)."""
    with open(path, "rb") as f:
        data = f.read()
    at = data.find(SYSTEM_MAGIC)
    if at < 0:
        raise ValueError("no System part (GTDEMSYS)")
    version, bom = struct.unpack("<II", data[at + 8:at + 16])
    if bom != 0x01020304:
        raise ValueError("another byte order")
    if version not in SYSTEM_VERSIONS:
        raise ValueError(f"System checkpoint format {version}, this script reads {SYSTEM_VERSIONS}")
    c = Cursor(data, at + 16)
    if c.take(4) != b"SIZE":
        raise ValueError("no SIZE section after the System's header")
    counts = [c.u64() for _ in range(9)]  # materials, walls, analytic, hooks, particles, bodies, ...
    n = counts[4]
    # PART follows CASE (strings and numbers of variable length): the tag followed by the particle count
    pos = at
    while True:
        pos = data.find(b"PART", pos + 1)
        if pos < 0:
            raise ValueError("no PART section")
        if struct.unpack("<Q", data[pos + 4:pos + 12])[0] == n:
            break
    c = Cursor(data, pos + 4)
    out = {"id": c.vec(n, "<i8", 1)[:, 0], "material": c.vec(n, "<i4", 1)[:, 0]}
    for k in ("radius", "mass", "inv_mass", "inertia", "inv_inertia"):
        out[k] = c.vec(n, "<f8", 1)[:, 0]
    for k in ("x", "v", "omega"):
        out[k] = c.vec(n, "<f8", 3)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("out")
    ap.add_argument("--density", type=float, default=1150.0, help="kg/m^3 (materials.PA6.density)")
    ap.add_argument("--box", type=float, nargs=6, required=True, metavar=("XLO", "XHI", "YLO", "YHI", "ZLO", "ZHI"))
    ap.add_argument("--no-omega", action="store_true", help="zero angular velocities (do not read checkpoint.bin)")
    ap.add_argument("--phase-file", help="write the screw's phase at the state's time [deg about -z] here")
    ap.add_argument("--rpm", type=float, default=150.0, help="screw.speed of the case")
    a = ap.parse_args()
    import importlib.util
    if importlib.util.find_spec("h5py") is None:
        raise SystemExit("state_to_data.py: needs python3-h5py (apt-get install python3-h5py)")
    fpath, step, time, ids, x, r, v = last_frame(a.run_dir)
    order = np.argsort(ids)
    ids, x, r, v = ids[order], x[order], r[order], v[order]
    w = np.zeros_like(v)
    omega_from = "zero (--no-omega)"
    if not a.no_omega:
        ck = os.path.join(a.run_dir, "checkpoint.bin")
        try:
            p = checkpoint_particles(ck)
        except (OSError, ValueError) as e:
            raise SystemExit(f"state_to_data.py: cannot read the angular velocities from {ck}: {e} "
                             "(--no-omega: start LIGGGHTS with zero angular velocities)")
        o = np.argsort(p["id"])
        same = (np.array_equal(p["id"][o], ids) and np.array_equal(p["radius"][o], r) and
                np.array_equal(p["x"][o], x) and np.array_equal(p["v"][o], v))
        if not same:
            raise SystemExit(f"state_to_data.py: {ck} is not the state of the last frame {fpath} "
                             "(ids, radii, positions or velocities differ); --no-omega to go on without it")
        w = p["omega"][o].copy()
        omega_from = f"{ck} (ids, radii, positions, velocities bitwise those of the frame)"
    lo, hi = lammps_data.check_in_box(x, r, a.box, "state_to_data.py")
    n = len(r)
    lammps_data.write_data(a.out, f"granutherm filled state {fpath} (step {step}, t = {time:.9g} s, {n} spheres)", lo,
                           hi, r, a.density, x, v, w)
    turns = a.rpm / 60.0 * time
    phase = 360.0 * (turns - np.floor(turns))
    if a.phase_file:
        with open(a.phase_file, "w") as f:
            f.write(f"{phase:.12g}\n")
    print(f"state_to_data: screw phase {phase:.6g} deg about -z ({turns:.6g} turns at t = {time:.9g} s)")
    print(f"state_to_data: {n} spheres at step {step}, t = {time:.6g} s, radii {r.min()*1e3:.4f}-{r.max()*1e3:.4f} mm, "
          f"z {x[:, 2].min()*1e3:.2f}-{x[:, 2].max()*1e3:.2f} mm, |v| max {np.abs(v).max():.3g} m/s, "
          f"|omega| max {np.abs(w).max():.3g} rad/s from {omega_from} -> {a.out}")


if __name__ == "__main__":
    sys.exit(main())
