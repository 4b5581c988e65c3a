# LAMMPS reads the dump of `vibrochute export-frames --format lammps-dump` back to the same state:
#   python3 lammps_reads_dump.py VIBROCHUTE RUN.h5 WORK_DIR [LMP]
# exports every 4th frame, then for the first, a middle and the last snapshot runs `lmp`: an empty
# periodic box, `read_dump ... x y z vx vy vz box yes add keep`, `write_dump` with 17 digits; the
# atoms LAMMPS holds must be the frame's grains (ids = engine id + 1, type 1 flowing, 2 base) at the
# same positions and velocities bit for bit, and its box the periodic cell.
import os
import subprocess
import sys

import h5py
import numpy as np

vibrochute, run, work = sys.argv[1], sys.argv[2], sys.argv[3]
lmp = sys.argv[4] if len(sys.argv) > 4 else "lmp"
os.makedirs(work, exist_ok=True)
dump = os.path.join(work, "run.lammpstrj")
every = 4
subprocess.run([vibrochute, "export-frames", run, "--format", "lammps-dump", "--every", str(every), "--out", dump],
               check=True)

f = h5py.File(run, "r")
steps = f["/frames/step"][:]
L, W = f["/frames"].attrs["box_length"], f["/frames"].attrs["box_width"]
picked = list(range(0, len(steps), every))
with open(dump) as d:
    in_dump = [int(next(d)) for line in d if line.startswith("ITEM: TIMESTEP")]
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


check(in_dump == [int(steps[k]) for k in picked], f"the dump holds every {every}th frame's step: {in_dump[:5]}...")
for k in sorted({picked[0], picked[len(picked) // 2], picked[-1]}):
    step = int(steps[k])
    back = os.path.join(work, f"back-{step}.dump")
    script = os.path.join(work, f"read-{step}.in")
    with open(script, "w") as s:
        s.write(f"""units lj
atom_style sphere
boundary p p f
region cell block 0 1 0 1 0 1
create_box 2 cell
read_dump {dump} {step} x y z vx vy vz box yes add keep
write_dump all custom {back} id type x y z vx vy vz modify format float %.17g sort id
""")
    out = subprocess.run([lmp, "-in", script, "-log", "none", "-screen", "none"], capture_output=True, text=True)
    check(out.returncode == 0, f"lmp read_dump of step {step}: exit {out.returncode} {out.stdout[-500:]}{out.stderr[-500:]}")
    if out.returncode != 0:
        continue
    with open(back) as b:
        lines = b.read().splitlines()
    box = [list(map(float, lines[i].split())) for i in (5, 6, 7)]
    rows = np.array([list(map(float, line.split())) for line in lines[9:]])
    ids, types = rows[:, 0].astype(np.int64), rows[:, 1].astype(np.int64)
    flowing_id, base_id = f["/frames/flowing/id"][:] + 1, f["/frames/base/id"][:] + 1
    expect_id = np.concatenate([flowing_id, base_id])
    order = np.argsort(expect_id)
    position = np.concatenate([f["/frames/flowing/position"][k], f["/frames/base/position"][k]])[order]
    velocity = np.concatenate([f["/frames/flowing/velocity"][k], f["/frames/base/velocity"][k]])[order]
    expect_type = np.concatenate([np.ones(len(flowing_id), np.int64), 2 * np.ones(len(base_id), np.int64)])[order]
    check(np.array_equal(ids, expect_id[order]), f"step {step}: LAMMPS holds every grain's id")
    check(np.array_equal(types, expect_type), f"step {step}: types 1 flowing, 2 base")
    check(np.array_equal(rows[:, 2:5], position), f"step {step}: positions bit for bit "
          f"(largest difference {np.abs(rows[:, 2:5] - position).max() if rows.shape[0] == position.shape[0] else 'n/a'})")
    check(np.array_equal(rows[:, 5:8], velocity), f"step {step}: velocities bit for bit")
    check(box[0] == [0.0, L] and box[1] == [0.0, W], f"step {step}: the periodic cell, got {box[0]} {box[1]}")
    print(f"step {step}: LAMMPS read {len(ids)} atoms ({int((types == 1).sum())} flowing, {int((types == 2).sum())} "
          f"base); box {box[0]} x {box[1]} x [{box[2][0]:.3f}, {box[2][1]:.3f}]")
if failures:
    print(f"{len(failures)} checks failed")
    sys.exit(1)
print(f"LAMMPS read_dump reads {len(in_dump)} snapshots back to the frames' state")
