# ASE (Debian's python3-ase, the extended XYZ format's reference reader) reads the file of
# `vibrochute export-frames --format extxyz` back to the frames: python3 ase_reads_extxyz.py VIBROCHUTE RUN.h5 WORK_DIR
# Every frame a structure: the periodic cell (Lattice, pbc T T F), positions, velo, omega, radius, id,
# type and Time equal to the run file's, bit for bit (17 digits).
import os
import subprocess
import sys

import ase.io
import h5py
import numpy as np

vibrochute, run, work = sys.argv[1], sys.argv[2], sys.argv[3]
os.makedirs(work, exist_ok=True)
path = os.path.join(work, "run.extxyz")
subprocess.run([vibrochute, "export-frames", run, "--format", "extxyz", "--out", path], check=True)
f = h5py.File(run, "r")
t = f["/frames/t"][:]
frames = ase.io.read(path, index=":", format="extxyz")
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


check(len(frames) == len(t), f"{len(frames)} structures for {len(t)} frames")
L, W = f["/frames"].attrs["box_length"], f["/frames"].attrs["box_width"]
n_flowing = len(f["/frames/flowing/id"])
for k, atoms in enumerate(frames):
    position = np.concatenate([f["/frames/flowing/position"][k], f["/frames/base/position"][k]])
    velocity = np.concatenate([f["/frames/flowing/velocity"][k], f["/frames/base/velocity"][k]])
    spin = np.concatenate([f["/frames/flowing/angular_velocity"][k], np.zeros_like(f["/frames/base/velocity"][k])])
    radius = np.concatenate([f["/frames/flowing/radius"][:], f["/frames/base/radius"][:]])
    ids = np.concatenate([f["/frames/flowing/id"][:], f["/frames/base/id"][:]]) + 1
    check(np.array_equal(atoms.get_positions(), position), f"frame {k}: positions")
    check(np.array_equal(atoms.arrays["velo"], velocity), f"frame {k}: velocities")
    check(np.array_equal(atoms.arrays["omega"], spin), f"frame {k}: angular velocities")
    check(np.array_equal(atoms.arrays["radius"], radius), f"frame {k}: radii")
    check(np.array_equal(atoms.arrays["id"], ids), f"frame {k}: ids")
    check(np.array_equal(atoms.arrays["type"][:n_flowing], np.ones(n_flowing)) and
          np.all(atoms.arrays["type"][n_flowing:] == 2), f"frame {k}: types 1 flowing, 2 base")
    cell = atoms.get_cell()[:]
    check(cell[0][0] == L and cell[1][1] == W and cell[2][2] > 0, f"frame {k}: the cell {cell.tolist()}")
    check(list(atoms.get_pbc()) == [True, True, False], f"frame {k}: pbc T T F")
    check(atoms.info.get("Time") == t[k], f"frame {k}: Time {atoms.info.get('Time')} against {t[k]}")
if failures:
    print(f"{len(failures)} checks failed")
    sys.exit(1)
print(f"ASE reads {len(frames)} frames of {len(frames[0])} grains back, bit for bit")
