"""Compares an ensemble of independent realisations with the stored reference ensemble.

A case (series) is run K times from different seeds; each run gives depth profiles (v_x, phi, Q_x
per bin) and the scalars of cases.dat (Q, v_s, H). The error bars come from the spread between the
realisations, not from batch means inside one run: the regression's flows are still accelerating
(a vibrated one for hundreds of time units), so a run's own samples are correlated over its whole
window, while the realisations are independent (chaos forgets the seed within ~1 time unit).

Per point (a bin of a profile, or a scalar) the statistic is the two-sample t with pooled variance,
    t = (mean_new - mean_ref) / (s_pooled sqrt(1/K_ref + 1/K_new)),
over the bins every realisation of both ensembles holds with >= 2 grains on average. A profile
fails when mean(t^2) (chi^2 per point) or max |t| exceeds its threshold; a scalar when |t| does.
The thresholds (THRESHOLDS below) were calibrated on many realisations of the unchanged engine
(tests/regression/README.md): an ensemble from other seeds passes them, mu + 10 % and gamma_n + 20 %
do not.

Usage:
  compare_ensembles.py REF_DIR NEW_DIR [--expect pass|differ] [--identical-to DIR]
--expect differ (a planted fault): exit 0 only when the comparison ran and found a difference.
--identical-to DIR: also report whether NEW_DIR's tables equal DIR's exactly (information, never a
failure: a change of round-off moves every trajectory, and the statistics must still pass).
Exit 1 on a failed expectation or a missing file.
"""
import math
import sys
from pathlib import Path

PROFILES = ("vx", "phi", "Qx")
SCALARS = ("Q", "v_s", "H")
# Calibrated 2026-12-18 (tests/regression/README.md): the largest null values seen, times a margin.
THRESHOLDS = {"chi2": 6.0, "worst": 6.0, "scalar": 5.0}


def table(path):
    names, rows = None, []
    for line in Path(path).read_text().splitlines():
        if line.startswith("#"):
            words = line[1:].split()
            if words and words[0] in ("z", "series"):  # the last comment line names the columns
                names = words
            continue
        if line.strip():
            rows.append(line.split())
    if names is None:
        raise SystemExit(f"{path}: no column-name line")
    return names, rows


def profile(path):
    names, rows = table(path)
    cols = {n: i for i, n in enumerate(names)}
    return {float(r[0]): {q: float(r[cols[q]]) for q in ("n",) + PROFILES} for r in rows}


def cases(path):
    """series -> list of {quantity: value}, one per realisation (row of cases.dat)."""
    names, rows = table(path)
    cols = {n: i for i, n in enumerate(names)}
    out = {}
    for r in rows:
        out.setdefault(r[cols["series"]], []).append({q: float(r[cols[q]]) for q in SCALARS})
    return out


def ensemble(folder):
    """series -> list of profiles (one per realisation), and series -> list of scalars."""
    folder = Path(folder)
    found = {}
    for f in folder.glob("*.profile.dat"):
        series, k = f.name[: -len(".profile.dat")].rsplit("-", 1)  # stems <series>-<k>
        found.setdefault(series, []).append((int(k), f))
    if not found:
        raise SystemExit(f"{folder}: no *.profile.dat")
    # In k order, as cases.dat's rows: realisation i is the same run in both.
    profiles = {s: [profile(f) for _, f in sorted(fs)] for s, fs in found.items()}
    return profiles, cases(folder / "cases.dat")


def mean_var(xs):
    m = sum(xs) / len(xs)
    return m, sum((x - m) ** 2 for x in xs) / (len(xs) - 1)


def t_value(ref, new):
    """Two-sample t, pooled variance; None when both spreads are zero."""
    (mr, vr), (mn, vn) = mean_var(ref), mean_var(new)
    kr, kn = len(ref), len(new)
    pooled = ((kr - 1) * vr + (kn - 1) * vn) / (kr + kn - 2)
    se = math.sqrt(pooled * (1 / kr + 1 / kn))
    if not se > 0:
        return None if mn == mr else math.inf
    return (mn - mr) / se


def profile_ts(ref, new, quantity):
    """(t, z) over the bins that every realisation holds, with >= 2 grains on average in both."""
    runs = ref + new
    common = set(runs[0])
    for p in runs[1:]:
        common &= set(p)
    out = []
    for z in sorted(common):
        if min(sum(p[z]["n"] for p in e) / len(e) for e in (ref, new)) < 2:
            continue
        t = t_value([p[z][quantity] for p in ref], [p[z][quantity] for p in new])
        if t is not None:
            out.append((t, z))
    return out


def compare(ref, new):
    """One line per curve and scalar: (label, statistic text, passed); passed is None when the check
    could not be made (missing realisations or bins). ref/new from ensemble()."""
    (ref_p, ref_c), (new_p, new_c) = ref, new
    lines = []
    for series in sorted(ref_p):
        if series not in new_p:
            lines.append((series, "no new realisations", None))
            continue
        kr, kn = len(ref_p[series]), len(new_p[series])
        for q in PROFILES:
            ts = profile_ts(ref_p[series], new_p[series], q)
            if len(ts) < 3:
                lines.append((f"{series} {q}", f"only {len(ts)} comparable bins", None))
                continue
            chi2 = sum(t * t for t, _ in ts) / len(ts)
            worst, at = max(ts, key=lambda p: abs(p[0]))
            ok = chi2 <= THRESHOLDS["chi2"] and abs(worst) <= THRESHOLDS["worst"]
            lines.append((f"{series} {q}", f"K {kr}/{kn}  bins {len(ts):3d}  chi2/point {chi2:7.2f}  "
                                           f"worst t {worst:+7.2f} at z = {at:.2f} d", ok))
        for q in SCALARS:
            r = [c[q] for c in ref_c.get(series, [])]
            n = [c[q] for c in new_c.get(series, [])]
            if len(r) < 2 or len(n) < 2:
                lines.append((f"{series} {q}", "fewer than two realisations in cases.dat", None))
                continue
            t = t_value(r, n)
            t = 0.0 if t is None else t
            (mr, vr), (mn, vn) = mean_var(r), mean_var(n)
            ok = abs(t) <= THRESHOLDS["scalar"]
            lines.append((f"{series} {q}", f"ref {mr:10.5g} +- {math.sqrt(vr / len(r)):8.3g}  new {mn:10.5g} +- "
                                           f"{math.sqrt(vn / len(n)):8.3g}  t {t:+7.2f}", ok))
    return lines


def identical(a, b):
    """Whether two data folders hold the same tables, byte for byte (comment lines aside)."""
    def rows(path):
        return [l for l in Path(path).read_text().splitlines() if l and not l.startswith("#")]
    names = sorted(p.name for p in Path(a).glob("*.profile.dat")) + ["cases.dat"]
    diff = [n for n in names if not (Path(b) / n).exists() or rows(Path(a) / n) != rows(Path(b) / n)]
    return diff


def main(argv):
    args = [a for a in argv if not a.startswith("--")]
    expect = "pass"
    same_as = None
    for i, a in enumerate(argv):
        if a == "--expect":
            expect = argv[i + 1]
        if a == "--identical-to":
            same_as = argv[i + 1]
    args = [a for a in args if a not in (expect, same_as)]
    ref_dir, new_dir = args
    lines = compare(ensemble(ref_dir), ensemble(new_dir))
    for label, text, ok in lines:
        print(f"{'ok  ' if ok else 'FAIL' if ok is False else 'NONE'} {label:14s} {text}")
    failed = [label for label, _, ok in lines if ok is False]
    broken = [label for label, _, ok in lines if ok is None]
    print(f"thresholds: chi2/point <= {THRESHOLDS['chi2']}, worst |t| <= {THRESHOLDS['worst']}, "
          f"scalar |t| <= {THRESHOLDS['scalar']}; {len(failed)} of {len(lines)} checks beyond them")
    if same_as is not None:
        diff = identical(new_dir, same_as)
        print("trajectories: identical to the stored runs (deviation exactly 0)" if not diff else
              f"trajectories: differ from the stored runs in {len(diff)} tables ({', '.join(diff[:4])}...)")
    if broken:
        print(f"FAIL: checks that could not be made: {', '.join(broken)}")
        return 1
    if expect == "differ":
        if failed:
            print(f"planted fault detected by: {', '.join(failed)}")
            return 0
        print("FAIL: the planted fault was not detected")
        return 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
