#!/usr/bin/python3
"""Compare one tier's fig-8 cases with another's, case by case (matched by table stem): the ratio of Q,
both Q_n, both verdicts and CPU times, sorted by S; a summary line at the end.

  figures/compare_tiers.py figures/data/quick/fig-8/cases.dat results/paper/fig-8/cases.dat --theta 26

README, Fidelity tiers: the default tier against the published paper tier."""
import argparse


def read_cases(path):
    """cases.dat rows by stem (columns named by the '# series ...' header line)."""
    rows, cols = {}, None
    with open(path) as f:
        for line in f:
            if line.startswith("# series"):
                cols = line[2:].split()
            elif line.strip() and not line.startswith("#"):
                if cols is None:
                    raise SystemExit(f"{path}: data before a '# series ...' header: not a fig-8 cases.dat")
                row = dict(zip(cols, line.split()))
                rows[row["stem"]] = row
    if cols is None:
        raise SystemExit(f"{path}: no '# series ...' header: not a fig-8 cases.dat")
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("tier", help="cases.dat of the tier to judge")
    ap.add_argument("reference", help="cases.dat of the reference tier (e.g. results/paper/fig-8/cases.dat)")
    ap.add_argument("--theta", type=float, help="only this inclination (degrees)")
    a = ap.parse_args()
    tier, ref = read_cases(a.tier), read_cases(a.reference)
    out = []
    for stem, t in tier.items():
        r = ref.get(stem)
        if r is None or (a.theta is not None and float(t["theta"]) != a.theta):
            continue
        out.append((float(t["S"]), float(t["A"]), float(t["f"]), float(t["Q"]) / float(r["Q"]), float(t["Q_n"]),
                    float(r["Q_n"]), t["verdict"], r["verdict"], float(t["cpu_seconds"]), float(r["cpu_seconds"])))
    if not out:
        raise SystemExit("no case is in both tables" + (f" at theta = {a.theta}" if a.theta is not None else ""))
    out.sort()
    print("# S A f Q/Q_ref Q_n Q_n_ref verdict verdict_ref cpu_s cpu_s_ref")
    for row in out:
        print("%.3g %.2g %.2g %.3f %.3g %.3g %s %s %.0f %.0f" % row)
    ratios = sorted(row[3] for row in out)
    print("# %d cases: Q/Q_ref min %.2f, median %.2f, max %.2f; CPU %.0f s against %.0f s" %
          (len(out), ratios[0], ratios[len(ratios) // 2], ratios[-1], sum(r[8] for r in out), sum(r[9] for r in out)))


if __name__ == "__main__":
    main()
