#!/usr/bin/env python3
"""`vibrochute run --engine lammps` (app/lammps_run.hpp, issue 20) against the engine's own runs.

  lammps_engine_test.py VIBROCHUTE SOURCE_DIR WORK MODE

MODE
  refusals   what cannot run is refused with exit 2 and the reason, before anything is built (no
             LAMMPS needed: a stand-in binary passes the search where the check is further on).
  trajectory the paper's scene on a vibrated base (A = 0.1 d, f = 3 f_g) from the loose start for
             1.5 sqrt(d/g), LAMMPS on 2 ranks against the engine, without and with the coarse-dt
             approach (its switch of time step at t = 0.6): the same state is gathered at the same
             steps, so the time series agree to round-off while the grains fall and land (<= 1e-7
             relative). Catches a gather at the wrong step, a wrong clock, switch or base phase, a
             wrong time step or force law.
  steady     the fixed base at theta = 26 deg, dt = 4e-4 (t_c / 10.6: CI length, like the steady-flow
             parity check), 300 sqrt(d/g) sampled after 60: `vibrochute reduce` of both run files
             agrees in Q, H, v_s and mean v_x within 3 combined standard errors and in the phi and
             v_x profiles bin by bin (Bonferroni over the bins, family-wise 1 %).
  campaign   Fig. 2's six cases at the smoke tier with run.engine = "lammps", run.ranks = 2 in the tier:
             planned, run by `campaign run-case`, reduced by `campaign data` and drawn by gnuplot
             exactly as the engine's own runs are (the figure's tables and PNG exist, every run file
             names LAMMPS).
  big        64 000 flowing grains (40 d x 40 d on 4 x 4 tiles of the paper's base: four times its
             grains per area, a layer ~37 d deep once landed) on 2
             ranks at dt = 2e-4: killed (SIGKILL) after a periodic checkpoint, resumed by the same
             command, stopped by SIGTERM, resumed again, finished, and reduced (label long).
"""
import math
import os
import signal
import subprocess
import sys
import time

VIB, SRC, WORK = (os.path.abspath(a) for a in sys.argv[1:4])
MODE = sys.argv[4]
SCENE = os.path.join(SRC, "campaigns", "scenes", "paper.toml")
os.makedirs(WORK, exist_ok=True)
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def run(args, env=None, **kw):
    e = dict(os.environ)
    e.update(env or {})
    return subprocess.run([VIB] + args, cwd=WORK, env=e, capture_output=True, text=True, **kw)


def record_peer_check(name):
    d = os.path.join(WORK, "..", "peer_checks")
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "LammpsEngine." + name + ".lmp"), "w") as f:
        f.write("lmp\n")


def require_lmp():
    if os.environ.get("VIBROCHUTE_PEERS") == "off":
        print("*** LAMMPS ENGINE NOT CHECKED: VIBROCHUTE_PEERS=off ***")
        sys.exit(77)
    lmp = os.environ.get("VIBROCHUTE_LMP") or next(
        (os.path.join(p, "lmp") for p in os.environ.get("PATH", "").split(":") if os.access(os.path.join(p, "lmp"), os.X_OK)), None)
    if not lmp:
        print("FAIL no `lmp`: install Debian's lammps (make deps) or opt out with VIBROCHUTE_PEERS=off")
        sys.exit(1)


def table(path):
    """Rows of a .dat table as dicts by the header's column names."""
    names, rows = {}, []
    for line in open(path):
        if line.startswith("# ") and line[2:3].isdigit():
            k, name = line[2:].split()[:2]
            names[int(k) - 1] = name
        elif not line.startswith("#") and line.strip():
            w = line.split()
            rows.append({names[i]: (w[i] if names[i] in ("label", "verdict") else float(w[i])) for i in range(len(w))})
    return rows


def series(path, name):
    import h5py
    with h5py.File(path, "r") as f:
        return f["timeseries/" + name][:]


if MODE == "refusals":
    stand_in = {"VIBROCHUTE_LMP": "/bin/true"}
    cases = [
        ("no LAMMPS named", ["--engine", "lammps"], {"VIBROCHUTE_LMP": "/nonexistent/lmp"}, "VIBROCHUTE_LMP"),
        ("no lmp on PATH", ["--engine", "lammps"], {"VIBROCHUTE_LMP": "", "PATH": "/nonexistent"}, "no `lmp` on PATH"),
        ("no mpirun", ["--engine", "lammps", "--ranks", "2"], dict(stand_in, VIBROCHUTE_MPIRUN="/nonexistent/mpirun"),
         "VIBROCHUTE_MPIRUN"),
        ("more ranks than cores", ["--engine", "lammps", "--ranks", "4096"],
         dict(stand_in, VIBROCHUTE_MPIRUN="/bin/true"), "--oversubscribe"),
        ("cell order", ["--engine", "lammps", "--set", "run.reorder=cells"], stand_in, "run.reorder"),
        ("ranks without LAMMPS", ["--ranks", "2"], {}, "run.engine"),
        ("threads on LAMMPS", ["--engine", "lammps", "--threads", "2"], stand_in, "--threads"),
    ]
    for what, extra, env, needle in cases:
        t0 = time.time()
        r = run(["run", SCENE, "--out", "refused.h5"] + extra, env=env, timeout=60)
        check(r.returncode == 2 and needle in r.stderr and time.time() - t0 < 10,
              f"{what}: exit {r.returncode} (want 2) in {time.time() - t0:.1f} s, says: {r.stderr.strip()[-200:]}")
    check(not os.path.exists(os.path.join(WORK, "refused.h5")), "no run file left by a refusal")

elif MODE == "trajectory":
    require_lmp()
    import h5py
    vibrated = ["--set", "vibration.amplitude=0.1", "--set", "vibration.frequency=3", "--set", "run.progress=off"]
    # The coarse-dt approach: the transient at approach.dt = 1e-4, run.dt = 5e-5 from the switch at t = 0.6
    # (steady.mode = fixed: the verdict is the start time), sampled from t = 0.8: the switch reaches LAMMPS at the
    # same step, with the base motion continued from there.
    approach = ["--set", "approach.dt=1e-4", "--set", "steady.mode=fixed", "--set", "steady.start_time=0.6",
                "--set", "approach.settle=0.2", "--set", "sampling.snapshots=40", "--set", "sampling.phases=40"]
    plain = ["--set", "run.duration=1.5", "--set", "steady.mode=off"]
    for name, sets, ranks, stem in (("from the loose start", plain, 2, "plain"),
                                    ("from the loose start, lmp alone (1 rank)", plain, 1, "alone"),
                                    ("with the coarse-dt approach", ["--set", "run.duration=1.5"] + approach, 2,
                                     "approach")):
        a = run(["run", SCENE, "--out", stem + "-engine.h5"] + vibrated + sets, timeout=300)
        b = run(["run", SCENE, "--out", stem + "-lammps.h5", "--engine", "lammps", "--ranks", str(ranks)] + vibrated +
                sets, timeout=600)
        check(a.returncode == 0, f"{name}: the engine's run: " + a.stderr[-300:])
        check(b.returncode == 0, f"{name}: the LAMMPS run: " + b.stderr[-300:])
        if a.returncode or b.returncode:
            continue
        ea, eb = os.path.join(WORK, stem + "-engine.h5"), os.path.join(WORK, stem + "-lammps.h5")
        with h5py.File(eb, "r") as f:
            check(f.attrs["engine"] == "lammps" and f.attrs["ranks"] == ranks and "LAMMPS" in f.attrs["engine_version"],
                  f"{name}: the run file names the engine: {f.attrs['engine']}, {f.attrs['engine_version']}, "
                  f"{f.attrs['ranks']} ranks")
        ta, tb = series(ea, "t"), series(eb, "t")
        check(len(ta) == len(tb) and (ta == tb).all(), f"{name}: the same rows at the same times ({len(ta)}, {len(tb)})")
        if len(ta) != len(tb):
            continue
        for q in ("base_offset", "mean_vx", "kinetic_energy", "rotational_energy", "contacts"):
            x, y = series(ea, q), series(eb, q)
            err = abs(x - y).max() / max(abs(x).max(), 1e-300)
            check(err <= 1e-7, f"{name}: {q}: max |engine - LAMMPS| / max |engine| = {err:.2e} (<= 1e-7) over t <= 1.5")
        # The cycle averages the detector reads: 8 probes a cycle, most handed over as LAMMPS's v̄_x alone.
        with h5py.File(ea, "r") as fa, h5py.File(eb, "r") as fb:
            x, y = fa["steady/blocks/mean_vx"][:], fb["steady/blocks/mean_vx"][:]
            check(len(x) == len(y) and len(x) >= 1 and (fa["steady/blocks/t"][:] == fb["steady/blocks/t"][:]).all(),
                  f"{name}: the same cycle blocks ({len(x)}, {len(y)})")
            if len(x) == len(y) and len(x):
                err = abs(x - y).max() / max(abs(x).max(), 1e-300)
                check(err <= 1e-7, f"{name}: cycle-averaged mean_vx: max relative difference {err:.2e} (<= 1e-7)")
            if "approach" in name:
                same = all(fa["steady"].attrs.get(k) == fb["steady"].attrs.get(k) for k in fa["steady"].attrs
                           if "switch" in k)
                check(same and any("switch" in k for k in fa["steady"].attrs),
                      f"{name}: the same switch: " + ", ".join(f"{k} = {fa['steady'].attrs[k]}" for k in fa["steady"].attrs
                                                               if "switch" in k))
                ss, sb = fa["samples/t"][:], fb["samples/t"][:]
                check(len(ss) == len(sb) == 40 and (ss == sb).all(), f"{name}: the same 40 snapshot times")
    # Resumed after the switch: stopped by SIGTERM once LAMMPS steps at run.dt, resumed from its checkpoint and
    # LAMMPS's restart. The switch and the sampling continue exactly; the flow the same up to the stop, and close
    # after it, not exactly: at a restart LAMMPS evaluates granular forces with full-step velocities, where a run that
    # went on uses half-step ones (read_restart doc), so the resumed trajectory departs by ~1e-6 and then diverges as
    # any perturbed granular flow does.
    cmd = [VIB, "run", SCENE, "--out", "resumed-lammps.h5", "--engine", "lammps", "--ranks", "2",
           "--checkpoint-every", "1000"] + vibrated + ["--set", "run.duration=1.5"] + approach
    for stale in ("resumed-lammps.h5", "resumed-lammps.h5.checkpoint"):
        if os.path.exists(os.path.join(WORK, stale)):
            os.remove(os.path.join(WORK, stale))
    p = subprocess.Popen(cmd, cwd=WORK, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True)
    seen = []
    for line_ in p.stderr:
        seen.append(line_)
        if "LAMMPS steps at dt" in line_:
            p.send_signal(signal.SIGTERM)
    p.wait()
    import re
    stop = re.search(r"stopped by a signal at t = ([0-9.]+)", "".join(seen))
    check(p.returncode == 75 and stop is not None,
          f"stopped after the switch: exit {p.returncode} (want 75): {''.join(seen)[-300:]}")
    r = subprocess.run(cmd, cwd=WORK, capture_output=True, text=True)
    check(r.returncode == 0 and "resuming" in r.stderr, "resumed to the end: " + r.stderr[-300:])
    if r.returncode == 0 and stop:
        t_stop = float(stop.group(1))
        ea, eb = os.path.join(WORK, "approach-engine.h5"), os.path.join(WORK, "resumed-lammps.h5")
        with h5py.File(ea, "r") as fa, h5py.File(eb, "r") as fb:
            keys = [k for k in fa["steady"].attrs if "switch" in k]
            check(all(fa["steady"].attrs[k] == fb["steady"].attrs[k] for k in keys), "resumed: the same switch")
            check((fa["samples/t"][:] == fb["samples/t"][:]).all(), "resumed: the same snapshot times")
        t, x, y = series(ea, "t"), series(ea, "mean_vx"), series(eb, "mean_vx")
        if len(x) == len(y):
            before = abs(x[t <= t_stop + 1e-9] - y[t <= t_stop + 1e-9]).max() / abs(x).max()
            after = t > t_stop + 1e-9
            first = abs(x[after][0] - y[after][0]) / abs(x).max() if after.any() else 0.0
            check(before <= 1e-12 and first <= 1e-4,
                  f"resumed at t = {t_stop}: mean_vx {before:.1e} from the engine's before, {first:.1e} at the first "
                  f"row after (<= 1e-12, <= 1e-4)")
        else:
            check(False, f"resumed: {len(y)} rows, the engine's run {len(x)}")
    if not failures:
        record_peer_check("Trajectory")

elif MODE == "steady":
    require_lmp()
    sets = ["--set", "run.dt=4e-4", "--set", "run.duration=400", "--set", "steady.mode=fixed",
            "--set", "steady.start_time=60", "--set", "sampling.snapshots=1500", "--set", "sampling.interval_steps=500",
            "--set", "run.progress=off"]
    t0 = time.time()
    a = run(["run", SCENE, "--out", "engine.h5"] + sets, timeout=900)
    t1 = time.time()
    b = run(["run", SCENE, "--out", "lammps.h5", "--engine", "lammps", "--ranks", "2"] + sets, timeout=1800)
    t2 = time.time()
    print(f"wall: engine {t1 - t0:.0f} s, LAMMPS on 2 ranks {t2 - t1:.0f} s")
    check(a.returncode == 0, "the engine's run: " + a.stderr[-300:])
    check(b.returncode == 0, "the LAMMPS run: " + b.stderr[-300:])
    if not failures:
        record_peer_check("SteadyFlow")
        r = run(["reduce", "engine.h5", "lammps.h5", "--to", "reduced", "--no-h5"], timeout=300)
        check(r.returncode == 0, "reduce reads both run files: " + r.stderr[-300:])
        rows = {row["label"]: row for row in table(os.path.join(WORK, "reduced", "summary.dat"))}
        e, l = rows["engine"], rows["lammps"]
        print(f"{'quantity':10} {'engine':>12} {'+-':>9} {'LAMMPS':>12} {'+-':>9} {'z':>6}")
        for q in ("Q", "H", "v_s", "mean_vx"):
            se = math.hypot(e[q + "_se"], l[q + "_se"])
            z = abs(e[q] - l[q]) / se
            print(f"{q:10} {e[q]:12.5g} {e[q + '_se']:9.3g} {l[q]:12.5g} {l[q + '_se']:9.3g} {z:6.2f}")
            check(z <= 3, f"{q}: |engine - LAMMPS| = {z:.2f} combined standard errors (<= 3)")
        pe = table(os.path.join(WORK, "reduced", "engine.profile.dat"))
        pl = table(os.path.join(WORK, "reduced", "lammps.profile.dat"))
        for q in ("phi_split", "vx"):
            pairs = [(a_, b_) for a_, b_ in zip(pe, pl)
                     if a_["n"] > 5 and b_["n"] > 5 and a_[q + "_se"] > 0 and b_[q + "_se"] > 0]
            m = len(pairs)
            # two-sided family-wise 1 % over m bins: z_crit from the normal tail, p = 0.01 / m
            zc = next(z / 100 for z in range(200, 600) if math.erfc(z / 100 / math.sqrt(2)) <= 0.01 / max(m, 1))
            zs = [abs(a_[q] - b_[q]) / math.hypot(a_[q + "_se"], b_[q + "_se"]) for a_, b_ in pairs]
            worst = max(zs) if zs else float("nan")
            check(m >= 10 and worst <= zc, f"{q} profile: worst of {m} bins at {worst:.2f} combined se (<= {zc:.2f})")

elif MODE == "campaign":
    require_lmp()
    import h5py
    import shutil
    root = os.path.join(WORK, "runs")
    shutil.rmtree(root, ignore_errors=True)
    tiers = os.path.join(WORK, "tiers.toml")
    with open(os.path.join(SRC, "campaigns", "tiers.toml")) as f:
        text = f.read()
    with open(tiers, "w") as f:
        f.write(text + '\n[smoke-lammps]\ndescription = "the smoke tier on LAMMPS, 2 ranks"\n'
                'set = { "run.duration" = 6.0, "steady.mode" = "fixed", "steady.start_time" = 4.0, '
                '"sampling.snapshots" = 40, "run.engine" = "lammps", "run.ranks" = 2, "run.progress" = "off" }\n')
    manifest = os.path.join(SRC, "campaigns", "fig-2.toml")
    common = ["--tier", "smoke-lammps", "--tiers", tiers, "--root", root]
    r = run(["campaign", "plan", manifest] + common + ["--makefile", os.path.join(WORK, "plan.mk")], timeout=120)
    check(r.returncode == 0, "campaign plan: " + r.stderr[-300:])
    cases = sorted(d for d in os.listdir(os.path.join(root, "smoke-lammps")) if os.path.isdir(os.path.join(root, "smoke-lammps", d)))
    for toml in os.listdir(os.path.join(root, "bases")):
        if toml.endswith(".toml"):
            b = run(["base", os.path.join(root, "bases", toml), "--set", "run.progress=off", "--out",
                     os.path.join(root, "bases", toml[:-5] + ".h5")], timeout=300)
            check(b.returncode == 0, "the base: " + b.stderr[-300:])
    for c in cases:
        r = run(["campaign", "run-case", os.path.join(root, "smoke-lammps", c)], timeout=600)
        check(r.returncode == 0, f"run-case {c}: " + r.stderr[-300:])
        with h5py.File(os.path.join(root, "smoke-lammps", c, "run.h5"), "r") as f:
            check(f.attrs["engine"] == "lammps" and f.attrs["ranks"] == 2, f"{c}: run by LAMMPS on 2 ranks")
    data = os.path.join(WORK, "data")
    r = run(["campaign", "data", manifest] + common + ["--to", data], timeout=300)
    check(r.returncode == 0, "campaign data: " + r.stderr[-300:])
    rows = [l for l in open(os.path.join(data, "cases.dat")) if l.strip() and not l.startswith("#")]
    check(len(cases) == 6 and len(rows) == 6, f"six cases planned, run and tabled ({len(cases)}, {len(rows)})")
    g = subprocess.run(["gnuplot", "-e", f"data='{data}'; out='{os.path.join(WORK, 'fig-2')}'",
                        os.path.join(SRC, "figures", "fig-2.gp")], cwd=SRC, capture_output=True, text=True)
    check(g.returncode == 0 and os.path.getsize(os.path.join(WORK, "fig-2.png")) > 10000,
          "gnuplot draws fig-2 from them: " + g.stderr[-300:])
    if not failures:
        record_peer_check("Campaign")

elif MODE == "big":
    require_lmp()
    sets = ["--set", "box.length=40", "--set", "box.width=40", "--set", "grains.count=64000", "--set", "base.tiles=4",
            "--set", "run.dt=2e-4", "--set", "run.duration=6", "--set", "steady.mode=fixed",
            "--set", "steady.start_time=4", "--set", "sampling.snapshots=20", "--set", "sampling.interval_steps=500",
            "--set", "sampling.z_top=100", "--set", "run.progress=lines"]
    cmd = [VIB, "run", SCENE, "--out", "big.h5", "--engine", "lammps", "--ranks", "2", "--checkpoint-every", "5"] + sets
    for stale in ("big.h5", "big.h5.checkpoint"):
        if os.path.exists(os.path.join(WORK, stale)):
            os.remove(os.path.join(WORK, stale))
    ckpt = os.path.join(WORK, "big.h5.checkpoint")

    def start_and_wait_for_checkpoint():
        """Starts the run; returns it once a periodic checkpoint newer than the start exists."""
        before = os.path.getmtime(ckpt) if os.path.exists(ckpt) else 0
        p = subprocess.Popen(cmd, cwd=WORK, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        t0 = time.time()
        while p.poll() is None and time.time() - t0 < 3000:
            if os.path.exists(ckpt) and os.path.getmtime(ckpt) > before:
                break
            time.sleep(0.5)
        return p

    # 1. killed hard (SIGKILL: no last checkpoint; LAMMPS ends at the end of its input), after a periodic one
    p = start_and_wait_for_checkpoint()
    p.kill()
    p.communicate()
    time.sleep(3)
    check(os.path.exists(ckpt) and not os.path.exists(os.path.join(WORK, "big.h5")), "killed: its checkpoint is left")
    # 2. resumed from it, then stopped by SIGTERM (it checkpoints and exits 75)
    p = start_and_wait_for_checkpoint()
    p.send_signal(signal.SIGTERM)
    out = p.communicate()[0]
    check(p.returncode == 75 and "resuming big.h5" in out,
          f"resumed after the kill, then stopped by SIGTERM: exit {p.returncode} (want 75): {out[-300:]}")
    # 3. resumed again, to the end
    r = subprocess.run(cmd, cwd=WORK, capture_output=True, text=True)
    import re
    m = re.search(r"resuming big.h5 from its checkpoint at t = ([0-9.]+)", r.stderr)
    check(r.returncode == 0 and m is not None and float(m.group(1)) < 4,
          "resumed before sampling began, and finished: " + r.stderr[-400:])
    if not failures:
        record_peer_check("BigScene")
        r = run(["reduce", "big.h5", "--to", "reduced", "--no-h5"], timeout=600)
        check(r.returncode == 0, "reduce reads it: " + r.stderr[-300:])
        row = table(os.path.join(WORK, "reduced", "summary.dat"))[0]
        import h5py
        with h5py.File(os.path.join(WORK, "big.h5"), "r") as f:
            n = f["final"].attrs.get("n_flowing", None) if "final" in f else None
            snaps = f["samples/t"].shape[0]
        check(snaps == 20, f"20 snapshots sampled ({snaps}); Q = {row['Q']:.5g}, H = {row['H']:.4g} d")
else:
    sys.exit("unknown mode " + MODE)

print(f"{MODE}: {'FAILED ' + str(len(failures)) if failures else 'passed'}")
sys.exit(1 if failures else 0)
