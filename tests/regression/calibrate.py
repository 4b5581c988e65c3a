"""Calibrates the CI regression's thresholds (tests/regression/README.md): the distribution of
compare_ensembles.py's statistics when nothing changed, and their values for planted faults.

Usage:
  calibrate.py POOL [POOL...] [--fault NAME=POOL]... [--ref-k 12] [--new-k 3] [--draws 2000]
POOL is CASE=DIR:SERIES[+DIR:SERIES...]: the realisations of one case at the reference parameters,
gathered from figure-data folders (`vibrochute campaign data` plus window_means.py) in which SERIES
names them. Each null draw takes ref-k of them as the reference and new-k others as the new ensemble.
A fault POOL (NAME=CASE=DIR:SERIES) is compared with the first ref-k realisations of its CASE.
Prints, per statistic, the null draws' median, 99th percentile and largest value, and each fault's.
"""
import random
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import compare_ensembles as ce  # noqa: E402


def pool(spec):
    case, sources = spec.split("=", 1)
    profiles, values = [], []
    for source in sources.split("+"):
        folder, series = source.rsplit(":", 1)
        p, v = ce.ensemble(folder)
        profiles += p[series]
        values += v[series]
    return case, (profiles, values)


def statistics(ref, new):
    """{label: value}: chi2 and worst per profile, |t| per scalar, for one case."""
    out = {}
    for q in ce.PROFILES:
        ts = ce.profile_ts(ref[0], new[0], q)
        out[f"{q} chi2"] = sum(t * t for t, _ in ts) / len(ts)
        out[f"{q} worst"] = max(abs(t) for t, _ in ts)
    for q in ce.SCALARS:
        out[q] = abs(ce.t_value([r[q] for r in ref[1]], [r[q] for r in new[1]]))
    return out


def main(argv):
    opts = {"--ref-k": "12", "--new-k": "3", "--draws": "2000"}
    pools, faults = {}, []
    it = iter(argv)
    for a in it:
        if a in opts:
            opts[a] = next(it)
        elif a == "--fault":
            name, spec = next(it).split("=", 1)
            faults.append((name, pool(spec)))
        else:
            case, p = pool(a)
            pools[case] = p
    kr, kn, draws = int(opts["--ref-k"]), int(opts["--new-k"]), int(opts["--draws"])
    rng = random.Random(1)
    for case, (profiles, values) in pools.items():
        n = len(profiles)
        if n < kr + kn:
            raise SystemExit(f"{case}: {n} realisations, fewer than {kr} + {kn}")
        null = []
        for _ in range(draws):
            idx = rng.sample(range(n), kr + kn)
            ref = ([profiles[i] for i in idx[:kr]], [values[i] for i in idx[:kr]])
            new = ([profiles[i] for i in idx[kr:]], [values[i] for i in idx[kr:]])
            null.append(statistics(ref, new))
        ref = (profiles[:kr], values[:kr])
        print(f"{case}: {n} realisations at the reference parameters; {draws} null draws of {kr} + {kn}")
        header = f"  {'statistic':10s} {'median':>8s} {'99 %':>8s} {'largest':>8s}"
        fault_stats = [(name, statistics(ref, f)) for name, (c, f) in faults if c == case]
        print(header + "".join(f" {name:>10s}" for name, _ in fault_stats))
        for label in null[0]:
            v = sorted(x[label] for x in null)
            row = f"  {label:10s} {v[len(v) // 2]:8.2f} {v[int(0.99 * (len(v) - 1))]:8.2f} {v[-1]:8.2f}"
            print(row + "".join(f" {s[label]:10.2f}" for _, s in fault_stats))
        # The chance that a whole null ensemble fails somewhere, at the thresholds in use.
        th = ce.THRESHOLDS
        fails = sum(any(x[f"{q} chi2"] > th["chi2"] or x[f"{q} worst"] > th["worst"] for q in ce.PROFILES) or
                    any(x[q] > th["scalar"] for q in ce.SCALARS) for x in null)
        print(f"  null draws beyond the thresholds {th}: {fails} of {draws}")


if __name__ == "__main__":
    main(sys.argv[1:])
