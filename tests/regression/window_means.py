"""Writes DATA/energies.dat: per case of a figure-data folder, the translational and rotational kinetic
energy per flowing grain averaged over the case's sampling window, read from its run file.

Usage: window_means.py RUNS_TIER_DIR DATA_DIR
RUNS_TIER_DIR holds <case id>/run.h5 (runs/<tier>); DATA_DIR is what `vibrochute campaign data`
wrote (its cases.dat names each case's series, k, stem and id). The window is that of the profiles:
from the first to the last snapshot (/samples/t). The rotational energy is where the contact's
friction shows most: mu + 10 % raises it by ~10 % on the vibrated case, where the profiles hardly move.
"""
import sys
import tomllib
from pathlib import Path

import h5py
import numpy as np


def main(runs, data):
    names, rows = None, []
    for line in (Path(data) / "cases.dat").read_text().splitlines():
        if line.startswith("# series "):
            names = line[2:].split()
        elif line.strip() and not line.startswith("#"):
            rows.append(dict(zip(names, line.split())))
    out = ["# kinetic energy per flowing grain over each case's sampling window (first to last snapshot)",
           "# written by tests/regression/window_means.py from the run files' /timeseries",
           "# units: E_kin, E_rot m_d g d (translational, rotational)",
           "# series k stem E_kin E_rot case_id"]
    for r in rows:
        with h5py.File(Path(runs) / r["case_id"] / "run.h5", "r") as f:
            scene = f.attrs["scene"]
            n = tomllib.loads(scene.decode() if isinstance(scene, bytes) else scene)["grains"]["count"]
            t = f["timeseries/t"][:]
            samples = f["samples/t"][:]
            inside = (t >= samples[0]) & (t <= samples[-1])
            if inside.sum() < 10:
                raise SystemExit(f"{r['case_id']}: fewer than 10 time-series rows in the sampling window")
            kin = float(np.mean(f["timeseries/kinetic_energy"][:][inside])) / n
            rot = float(np.mean(f["timeseries/rotational_energy"][:][inside])) / n
        out.append(f"{r['series']} {r['k']} {r['stem']} {kin:.10g} {rot:.10g} {r['case_id']}")
    (Path(data) / "energies.dat").write_text("\n".join(out) + "\n")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
