#!/usr/bin/python3
"""Cheap transients against cold runs at the paper's dt (issue 16): `make approach-validation`.

Usage: figures/continuation_validation.py DATA_DIR RUNS_DIR [--out FILE] [--check Z]
DATA_DIR is figures/data/<tier>; RUNS_DIR is runs/<tier>, where each case's run.h5 gives its CPU time.
The cold runs (loose start, dt = 5e-5 throughout) are approach-validation's series `cold`. Against
each, where present: `cold-seed2` of approach-validation (the null: another realisation of the cold
run), `coarse` of approach-validation (the coarse-dt approach), `warm` of
warm-validation (a warm start from the fixed base of its theta) and `warm` of
warm-validation-neighbour (warm from S = 200 with the coarse-dt approach). For each of Q, mean v_x,
v_s and H: both values with their standard errors (batch means over batches of >= 10 tau_int where the
window allows) and z = (method - cold) / sqrt(se_cold^2 + se_method^2). With --check Z the exit
status is 1 when a pair sampled after a steady verdict in both has |z| > Z in any quantity.
"""
import argparse
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from claims import read_table  # noqa: E402

QUANTITIES = [("Q", "Q"), ("mean_vx", "v̄_x"), ("v_s", "v_s"), ("H", "H")]
# (figure folder, series, what the method is)
# The first is the null: the cold run again from another placement of the grains (seed 2, same base), so
# its z shows how far two cold realisations differ against the batch-means error bars.
METHODS = [
    ("approach-validation", "cold-seed2", "cold, seed 2 (null)"),
    ("approach-validation", "coarse", "coarse dt"),
    ("warm-validation", "warm", "warm from fixed"),
    ("warm-validation-neighbour", "warm", "warm from S=200 + coarse dt"),
]


def run_cpu(runs, case_id):
    """The CPU seconds of a case's run file (NaN where it is missing)."""
    path = Path(runs) / case_id / "run.h5"
    if not path.exists():
        return math.nan
    import h5py
    with h5py.File(path, "r") as f:
        return float(f.attrs.get("cpu_seconds", math.nan))


def fmt(v, se):
    if not math.isfinite(v):
        return "–"
    digits = 3 if abs(v) >= 10 else 4
    return f"{v:.{digits}g} ± {se:.2g}"


def key(r):
    return (r["theta"], r["A"], r["f"])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("data")
    ap.add_argument("runs")
    ap.add_argument("--out")
    ap.add_argument("--check", type=float)
    a = ap.parse_args()
    table = Path(a.data) / "approach-validation" / "cases.dat"
    if not table.exists():
        print(f"error: {table}: no such file (run `make approach-validation FIDELITY=paper` first)", file=sys.stderr)
        return 2
    cold = {key(r): r for r in read_table(table) if r["series"] == "cold"}
    lines = ["# Cheap transients against cold runs at the paper's dt", "",
             f"From `{a.data}`; runs in `{a.runs}`. z = (method − cold) / √(se_cold² + se_method²). Verdict times in "
             "sqrt(d/g); coarse dt: the verdict at dt = 2e-4, then 50 at 5e-5 before sampling. CPU: the case's own run.", "",
             "| θ | A | f | S | method | cold: verdict at t | method: verdict at t | " +
             " | ".join(f"{n} cold | {n} method | z" for _, n in QUANTITIES) + " | CPU s cold / method |",
             "|" + "---|" * (7 + 3 * len(QUANTITIES) + 1)]
    worst, failures, compared = 0.0, [], 0
    cpu, zs = {}, {}
    for folder, series, label in METHODS:
        path = Path(a.data) / folder / "cases.dat"
        if not path.exists():
            continue
        for w in sorted((r for r in read_table(path) if r["series"] == series and key(r) in cold), key=key):
            k = key(w)
            c = cold[k]
            both_steady = c["steady"] == 1 and w["steady"] == 1
            cells = [f"{k[0]:g}", f"{k[1]:g}", f"{k[2]:g}", f"{c['S']:.3g}", label,
                     f"{c['verdict']} {c['verdict_time']:.0f}", f"{w['verdict']} {w['verdict_time']:.0f}"]
            for col, _ in QUANTITIES:
                vc, sc, vw, sw = c[col], c[col + "_se"], w[col], w[col + "_se"]
                z = (vw - vc) / math.hypot(sc, sw) if math.hypot(sc, sw) > 0 else math.nan
                cells += [fmt(vc, sc), fmt(vw, sw), f"{z:+.1f}" if math.isfinite(z) else "–"]
                if both_steady and math.isfinite(z):
                    zs.setdefault(label, []).append(z)
                    worst = max(worst, abs(z))
                    if a.check is not None and abs(z) > a.check:
                        failures.append(f"{label}, theta {k[0]:g}, A {k[1]:g}, f {k[2]:g}: {col} z = {z:+.2f}")
            compared += both_steady
            tc, tw = run_cpu(a.runs, c["case_id"]), run_cpu(a.runs, w["case_id"])
            if math.isfinite(tc) and math.isfinite(tw):
                sums = cpu.setdefault(label, [0.0, 0.0, 0])
                sums[0] += tc
                sums[1] += tw
                sums[2] += 1
            cells.append(f"{tc:.0f} / {tw:.0f}")
            lines.append("| " + " | ".join(cells) + " |")
    lines += ["", f"{compared} pairs steady in both; largest |z| among them {worst:.2f}."]
    for label, z in zs.items():
        lines.append(f"- {label}: rms z {math.sqrt(sum(x * x for x in z) / len(z)):.2f} over {len(z)} comparisons "
                     f"(1 if the error bars are right and the method unbiased), largest |z| {max(abs(x) for x in z):.1f}.")
    for label, (tc, tw, n) in cpu.items():
        lines.append(f"- {label}: {n} cases, CPU cold {tc / 60:.1f} min, {label} {tw / 60:.1f} min ({tc / tw:.2f}x).")
    text = "\n".join(lines) + "\n"
    if a.out:
        Path(a.out).parent.mkdir(parents=True, exist_ok=True)
        Path(a.out).write_text(text)
        print(f"[validation] {a.out}")
    else:
        print(text)
    if failures:
        print("validation: |z| > %g in: %s" % (a.check, "; ".join(failures)), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
