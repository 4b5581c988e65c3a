#!/usr/bin/python3
"""Cold against coarse-dt approach at the paper's dt (issue 16): `make approach-validation`.

Usage: figures/approach_validation.py DATA_DIR RUNS_DIR [--out FILE] [--check Z]
DATA_DIR is figures/data/<tier>/approach-validation (its cases.dat, series `cold` and `coarse`, the same
(theta, A, f) in each); RUNS_DIR is runs/<tier>, where each case's run.h5 gives its CPU time and its
switch. For each case and each of Q, mean v_x, v_s and H: both values with their standard errors
(batch means over batches of >= 10 tau_int where the window allows: the reduction says when not) and
z = (coarse - cold) / sqrt(se_cold^2 + se_coarse^2). With --check Z the exit status is 1 when a case
sampled after a steady verdict in both runs has |z| > Z in any quantity: the comparison as a test.
"""
import argparse
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from claims import read_table  # noqa: E402

QUANTITIES = [("Q", "Q"), ("mean_vx", "v̄_x"), ("v_s", "v_s"), ("H", "H")]


def run_facts(runs, case_id):
    """CPU seconds, switch time and time step of a case's run file (None where it is missing)."""
    path = Path(runs) / case_id / "run.h5"
    if not path.exists():
        return None
    import h5py
    with h5py.File(path, "r") as f:
        steady = f["/steady"].attrs
        return {
            "cpu": float(f.attrs.get("cpu_seconds", math.nan)),
            "switch": float(steady["switch_time"]) if "switch_time" in steady else math.nan,
        }


def fmt(v, se):
    if not math.isfinite(v):
        return "–"
    digits = 3 if abs(v) >= 10 else 4
    return f"{v:.{digits}g} ± {se:.2g}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("data")
    ap.add_argument("runs")
    ap.add_argument("--out")
    ap.add_argument("--check", type=float)
    a = ap.parse_args()
    table = Path(a.data) / "cases.dat"
    if not table.exists():
        print(f"error: {table}: no such file (run `make approach-validation` first)", file=sys.stderr)
        return 2
    rows = read_table(table)
    key = lambda r: (r["theta"], r["A"], r["f"])
    cold = {key(r): r for r in rows if r["series"] == "cold"}
    coarse = {key(r): r for r in rows if r["series"] == "coarse"}
    if not cold or set(cold) != set(coarse):
        print(f"error: {table}: series cold and coarse must hold the same (theta, A, f)", file=sys.stderr)
        return 2
    lines = ["# The coarse-dt approach against cold runs at the paper's dt", "",
             f"From `{table}`; runs in `{a.runs}`. z = (coarse − cold) / √(se_cold² + se_coarse²); "
             "verdict times in sqrt(d/g) (coarse: the detector's verdict at dt = 2e-4, then 50 at 5e-5 before sampling).", "",
             "| θ | A | f | S | cold: verdict at t | coarse: verdict at t | " +
             " | ".join(f"{n} cold | {n} coarse | z" for _, n in QUANTITIES) + " | CPU s cold / coarse |",
             "|" + "---|" * (6 + 3 * len(QUANTITIES) + 1)]
    worst, failures, compared = 0.0, [], 0
    cpu_cold = cpu_coarse = 0.0
    for k in sorted(cold):
        c, w = cold[k], coarse[k]
        fc, fw = run_facts(a.runs, c["case_id"]), run_facts(a.runs, w["case_id"])
        both_steady = c["steady"] == 1 and w["steady"] == 1
        cells = [f"{k[0]:g}", f"{k[1]:g}", f"{k[2]:g}", f"{c['S']:.3g}",
                 f"{c['verdict']} {c['verdict_time']:.0f}", f"{w['verdict']} {w['verdict_time']:.0f}"]
        for col, _ in QUANTITIES:
            vc, sc, vw, sw = c[col], c[col + "_se"], w[col], w[col + "_se"]
            z = (vw - vc) / math.hypot(sc, sw) if math.hypot(sc, sw) > 0 else math.nan
            cells += [fmt(vc, sc), fmt(vw, sw), f"{z:+.1f}" if math.isfinite(z) else "–"]
            if both_steady and math.isfinite(z):
                worst = max(worst, abs(z))
                if a.check is not None and abs(z) > a.check:
                    failures.append(f"theta {k[0]:g}, A {k[1]:g}, f {k[2]:g}: {col} z = {z:+.2f}")
        if both_steady:
            compared += 1
        if fc and fw:
            cpu_cold += fc["cpu"]
            cpu_coarse += fw["cpu"]
            cells.append(f"{fc['cpu']:.0f} / {fw['cpu']:.0f}")
        else:
            cells.append("–")
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", f"{compared} of {len(cold)} cases steady in both; largest |z| among them {worst:.2f}. "
              f"CPU time, all cases: cold {cpu_cold / 60:.1f} min, coarse {cpu_coarse / 60:.1f} min"
              + (f" ({cpu_cold / cpu_coarse:.2f}x)" if cpu_coarse > 0 else "") + "."]
    text = "\n".join(lines) + "\n"
    if a.out:
        Path(a.out).parent.mkdir(parents=True, exist_ok=True)
        Path(a.out).write_text(text)
        print(f"[approach-validation] {a.out}")
    else:
        print(text)
    if failures:
        print("approach validation: |z| > %g in: %s" % (a.check, "; ".join(failures)), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
