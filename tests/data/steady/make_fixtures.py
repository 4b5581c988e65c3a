#!/usr/bin/python3
"""Cycle-averaged v̄_x series of real runs, as the steady-state detector reads them (1-unit blocks of
whole base cycles), from run files made with steady.mode = off (README, "Steady state").

Usage: make_fixtures.py RUN.h5 FREQUENCY OUT.dat [note]
Takes /steady/blocks when the run file has them, else averages /timeseries/mean_vx (which must then
sample at least 8 points a cycle) over the same blocks.
"""
import sys
import h5py
import numpy as np

path, f, out = sys.argv[1], float(sys.argv[2]), sys.argv[3]
note = sys.argv[4] if len(sys.argv) > 4 else ''
h = h5py.File(path, 'r')
if 'steady/blocks/t' in h:
    t, m = h['steady/blocks/t'][:], h['steady/blocks/mean_vx'][:]
    how = '/steady/blocks'
else:
    ts, v = h['timeseries/t'][:], h['timeseries/mean_vx'][:]
    B = (max(1, round(f)) / f) if f > 0 else 1.0
    nb = int(ts[-1] // B)
    idx = np.floor(ts / B - 1e-9).astype(int)
    idx[idx < 0] = 0
    keep = idx < nb
    m = np.bincount(idx[keep], weights=v[keep], minlength=nb) / np.bincount(idx[keep], minlength=nb)
    t = (np.arange(nb) + 0.5) * B
    how = f'/timeseries/mean_vx every {ts[1] - ts[0]:.4g} averaged over blocks of {B:.4g}'
scene = h.attrs['scene'].decode() if isinstance(h.attrs['scene'], bytes) else h.attrs['scene']
git = h.attrs.get('git_hash', b'')
git = git.decode() if isinstance(git, bytes) else git
with open(out, 'w') as o:
    o.write(f'# cycle-averaged mean v_x of a run of the paper scene at the paper dt: {note}\n')
    o.write(f'# from {how}; vibrochute {git}\n')
    for line in scene.splitlines():
        if any(k in line for k in ('angle =', 'amplitude =', 'frequency =', 'dt =', 'duration =', 'initial_packing')):
            o.write(f'#   {line.strip()}\n')
    o.write('# t[sqrt(d/g)] mean_vx[sqrt(gd)]\n')
    for a, b in zip(t, m):
        o.write(f'{a:.6g} {b:.8g}\n')
print(f'{out}: {len(t)} blocks to t = {t[-1] + 0.5 * (t[1] - t[0]):.1f}')
