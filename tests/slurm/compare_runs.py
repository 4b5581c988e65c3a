#!/usr/bin/python3
"""Two run files hold the same physics, bit for bit: tests/slurm/compare_runs.py A.h5 B.h5

Every dataset of every group (time series, steady-state checks, per-snapshot bin sums, final state,
base) must have the same dtype, shape and bytes, and every attribute the same value, except the
root attributes that describe the process rather than the physics (when, how long, which command).
Exit 0 when equal, 1 with the first differences listed otherwise.
"""
import sys

import h5py
import numpy as np

# Provenance of the process, not of the physics (docs/hdf5-layout.md, "/ (root attributes)").
PROCESS_ATTRIBUTES = {"command_line", "created_utc", "wall_seconds", "cpu_seconds", "threads", "steps_per_second",
                      "particle_steps_per_second"}


def same_value(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def inventory(f):
    datasets, groups = {}, {"/": f}
    f.visititems(lambda name, obj: (datasets if isinstance(obj, h5py.Dataset) else groups).__setitem__(name, obj))
    return datasets, groups


def compare(path_a, path_b):
    problems, n_data, n_attr = [], 0, 0
    with h5py.File(path_a, "r") as fa, h5py.File(path_b, "r") as fb:
        da, ga = inventory(fa)
        db, gb = inventory(fb)
        for what, a, b in (("dataset", da, db), ("group", ga, gb)):
            for name in sorted(set(a) ^ set(b)):
                problems.append(f"{what} {name} only in {path_a if name in a else path_b}")
        for name in sorted(set(da) & set(db)):
            n_data += 1
            if not same_value(da[name][()], db[name][()]):
                problems.append(f"dataset {name} differs")
        objects = {**{k: (v, db[k]) for k, v in da.items() if k in db}, **{k: (v, gb[k]) for k, v in ga.items() if k in gb}}
        for name, (oa, ob) in sorted(objects.items()):
            for key in sorted(set(oa.attrs) | set(ob.attrs)):
                if name == "/" and key in PROCESS_ATTRIBUTES:
                    continue
                n_attr += 1
                if key not in oa.attrs or key not in ob.attrs:
                    problems.append(f"attribute {name}@{key} missing from one file")
                elif not same_value(oa.attrs[key], ob.attrs[key]):
                    problems.append(f"attribute {name}@{key} differs: {oa.attrs[key]!r} vs {ob.attrs[key]!r}"[:300])
    return problems, n_data, n_attr


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    problems, n_data, n_attr = compare(sys.argv[1], sys.argv[2])
    if problems:
        print(f"DIFFERENT: {sys.argv[1]} vs {sys.argv[2]}:")
        for p in problems[:20]:
            print("  " + p)
        sys.exit(1)
    print(f"equal bit for bit: {n_data} datasets, {n_attr} attributes ({sys.argv[1]} = {sys.argv[2]})")


if __name__ == "__main__":
    main()
