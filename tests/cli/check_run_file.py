"""Reads a run file with h5py as a user would, and checks its layout and provenance."""
import sys

import h5py
import numpy as np

with h5py.File(sys.argv[1], "r") as f:
    for key in ("engine_version", "git_hash", "scene", "seed", "command_line", "kernel"):
        assert key in f.attrs, f"missing provenance attribute {key}"
    assert "[gravity]" in f.attrs["scene"]
    # The cost of the run: wall and CPU seconds (one thread: CPU time cannot much exceed wall time).
    assert f.attrs["threads"] == 1
    assert 0 < f.attrs["cpu_seconds"] <= 1.5 * f.attrs["wall_seconds"] + 0.1, (f.attrs["cpu_seconds"], f.attrs["wall_seconds"])
    t = f["timeseries/t"][:]
    vx = f["timeseries/mean_vx"][:]
    assert len(t) == len(vx) > 10 and np.all(np.diff(t) > 0)
    assert np.all(np.isfinite(vx))
    # The energy ledger's balance (sim/energy_ledger.hpp): it closes within the advisor's bound,
    # 0.2 (omega0 dt)^2 = 2.74e-4 at the paper's dt (`vibrochute check` prints it).
    ts = f["timeseries"]
    for key in ("elastic_energy", "work_gravity", "work_base", "dissipated_normal", "dissipated_friction",
                "energy_change", "ledger_residual", "ledger_relative_residual"):
        assert ts[key].shape == t.shape and np.all(np.isfinite(ts[key][:])), key
        assert ts[key].attrs["unit"] == ("1" if key == "ledger_relative_residual" else "m_d g d"), key
    books = (ts["work_gravity"][:] + ts["work_base"][:] - ts["dissipated_normal"][:] - ts["dissipated_friction"][:]
             - ts["energy_change"][:])
    assert np.allclose(books, ts["ledger_residual"][:], rtol=0, atol=1e-9 * ts["work_gravity"][-1])
    assert np.max(np.abs(ts["ledger_relative_residual"][:])) < 2.74e-4
    assert ts["work_gravity"][-1] > 0 and ts["dissipated_friction"][-1] > 0
    pos = f["final/position"][:]
    assert pos.shape == (1000, 3), pos.shape
    assert f["base/position"].shape[1] == 3
    assert f["timeseries/mean_vx"].attrs["unit"] == "sqrt(g d)"
    print(f"ok: {len(t)} rows, t_end = {t[-1]:.2f}, mean vx = {vx[-1]:.4f}, {f['base/position'].shape[0]} base grains, "
          f"ledger residual {ts['ledger_relative_residual'][-1]:.3g}")
