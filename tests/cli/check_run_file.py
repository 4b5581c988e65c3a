"""Reads a run file with h5py as a user would, and checks its layout and provenance."""
import sys

import h5py
import numpy as np

with h5py.File(sys.argv[1], "r") as f:
    for key in ("engine_version", "git_hash", "scene", "seed", "command_line", "kernel"):
        assert key in f.attrs, f"missing provenance attribute {key}"
    assert "[gravity]" in f.attrs["scene"]
    t = f["timeseries/t"][:]
    vx = f["timeseries/mean_vx"][:]
    assert len(t) == len(vx) > 10 and np.all(np.diff(t) > 0)
    assert np.all(np.isfinite(vx))
    pos = f["final/position"][:]
    assert pos.shape == (1000, 3), pos.shape
    assert f["base/position"].shape[1] == 3
    assert f["timeseries/mean_vx"].attrs["unit"] == "sqrt(g d)"
    print(f"ok: {len(t)} rows, t_end = {t[-1]:.2f}, mean vx = {vx[-1]:.4f}, {f['base/position'].shape[0]} base grains")
