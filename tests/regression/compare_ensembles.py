"""The CI regression's verdict: an ensemble of independent realisations against the stored reference.

A case (series) is run K times from different seeds; each run gives depth profiles (v_x, phi, Q_x per
bin), the scalars of cases.dat (Q, v_s, H) and the kinetic energies per grain over the sampling window
(energies.dat, tests/regression/window_means.py). The error bars come from the spread between the
realisations, not from batch means inside one run: the regression's flows are still accelerating at
t = 20-30 (the vibrated one for hundreds of time units), so a run's own samples are correlated over its
whole window (tau_int as long as the window), while the realisations are independent (chaos forgets
the seed within ~1 time unit: the trajectory error grows e-fold every 0.019, tests/lammps/README.md).

Per point (a bin of a profile, or a scalar) the statistic is the two-sample t with pooled variance,
    t = (mean_new - mean_ref) / (s_pooled sqrt(1/K_ref + 1/K_new)),
over the bins that every realisation of both ensembles holds, with >= 2 grains on average. A profile
fails when mean(t^2) (chi^2 per point) or max |t| passes its threshold, a scalar when |t| does. The
thresholds were calibrated on 20 realisations of each case (tests/regression/calibrate.py): above the
largest values of 4000 null draws of 16 + 4.

Usage:
  compare_ensembles.py REF_DIR NEW_DIR [--expect pass|differ] [--series NAME]... [--identical-to DIR]
  compare_ensembles.py --trim FROM_DIR TO_DIR       (copies the tables the comparison reads)
--expect differ (a planted fault): exit 0 only when every check could be made and one fails.
--series: compare these series only (default: every series of REF_DIR).
--identical-to DIR: also say whether NEW_DIR's tables equal DIR's exactly (information, never a failure:
a change of round-off moves every trajectory, and the statistics must still pass).
Exit 1 on a failed expectation, a check that could not be made or a missing file.
"""
import math
import sys
from pathlib import Path

PROFILES = ("vx", "phi", "Qx")
SCALARS = ("Q", "v_s", "H", "E_kin", "E_rot")
# Calibrated 2026-12-18 (calibrate.py; tests/regression/README.md): in 4000 null draws of 16 + 4
# realisations per case the largest values were chi2/point 10.8, worst |t| 7.2, scalar |t| 5.2.
THRESHOLDS = {"chi2": 12.0, "worst": 7.5, "scalar": 6.0}
PROFILE_COLUMNS = ("z", "n") + PROFILES


def table(path):
    """The column names (the last comment line starting with one of them) and the rows, as text."""
    names, rows = None, []
    for line in Path(path).read_text().splitlines():
        if line.startswith("#"):
            words = line[1:].split()
            if words and words[0] in ("z", "series"):
                names = words
            continue
        if line.strip():
            rows.append(line.split())
    if names is None:
        raise SystemExit(f"{path}: no column-name line")
    return names, rows


def profile(path):
    names, rows = table(path)
    col = {n: i for i, n in enumerate(names)}
    return {float(r[0]): {q: float(r[col[q]]) for q in ("n",) + PROFILES} for r in rows}


def scalars(folder):
    """series -> {k: {quantity: value}} from cases.dat and energies.dat."""
    out = {}
    for name in ("cases.dat", "energies.dat"):
        names, rows = table(Path(folder) / name)
        col = {n: i for i, n in enumerate(names)}
        for r in rows:
            row = out.setdefault(r[col["series"]], {}).setdefault(int(r[col["k"]]), {})
            row.update({q: float(r[col[q]]) for q in SCALARS if q in col})
    return out


def ensemble(folder):
    """series -> list of profiles and series -> list of scalar rows, both in k order."""
    folder = Path(folder)
    found = {}
    for f in folder.glob("*.profile.dat"):
        series, k = f.name[: -len(".profile.dat")].rsplit("-", 1)  # stems <series>-<k>
        found.setdefault(series, []).append((int(k), f))
    if not found:
        raise SystemExit(f"{folder}: no *.profile.dat")
    rows = scalars(folder)
    profiles, values = {}, {}
    for series, fs in found.items():
        fs.sort()
        profiles[series] = [profile(f) for _, f in fs]
        values[series] = [rows.get(series, {}).get(k, {}) for k, _ in fs]
    return profiles, values


def mean_var(xs):
    m = sum(xs) / len(xs)
    return m, sum((x - m) ** 2 for x in xs) / (len(xs) - 1)


def t_value(ref, new):
    """Two-sample t with pooled variance; 0 when both spreads and the means agree exactly."""
    (mr, vr), (mn, vn) = mean_var(ref), mean_var(new)
    kr, kn = len(ref), len(new)
    se = math.sqrt(((kr - 1) * vr + (kn - 1) * vn) / (kr + kn - 2) * (1 / kr + 1 / kn))
    if not se > 0:
        return 0.0 if mn == mr else math.inf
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
        out.append((t_value([p[z][quantity] for p in ref], [p[z][quantity] for p in new]), z))
    return out


def compare(ref, new, series_list):
    """[(label, text, verdict)]: verdict True (within), False (beyond a threshold) or None (the check
    could not be made: missing realisations, bins or values)."""
    (ref_p, ref_s), (new_p, new_s) = ref, new
    lines = []
    for series in series_list:
        if series not in ref_p or series not in new_p or len(new_p[series]) < 2:
            lines.append((series, "fewer than two realisations in one of the ensembles", None))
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
            r = [row[q] for row in ref_s[series] if q in row]
            n = [row[q] for row in new_s[series] if q in row]
            if len(r) != kr or len(n) != kn:
                lines.append((f"{series} {q}", "missing in cases.dat or energies.dat", None))
                continue
            t = t_value(r, n)
            (mr, vr), (mn, vn) = mean_var(r), mean_var(n)
            lines.append((f"{series} {q}", f"K {kr}/{kn}  ref {mr:10.5g} +- {math.sqrt(vr / kr):8.3g}   new {mn:10.5g} "
                                           f"+- {math.sqrt(vn / kn):8.3g}   t {t:+7.2f}", abs(t) <= THRESHOLDS["scalar"]))
    return lines


def trimmed_rows(path):
    """A table's rows as text in the columns the comparison reads (a profile's z, n and quantities; a
    case table's series, k and scalars), so that a new column or a new case id changes nothing."""
    names, rows = table(path)
    wanted = PROFILE_COLUMNS if names[0] == "z" else ("series", "k") + SCALARS
    keep = [names.index(c) for c in wanted if c in names]
    return [" ".join(r[i] for i in keep) for r in rows]


def trim(src, dst):
    """Copies cases.dat and energies.dat, and each profile reduced to the columns compared."""
    dst = Path(dst)
    dst.mkdir(parents=True, exist_ok=True)
    for f in sorted(Path(src).glob("*.profile.dat")):
        # The reducer's first two lines (its source run, the scene); its batch-means line is not
        # what the regression's errors are (they come from the spread between realisations).
        head = [l for l in f.read_text().splitlines()[:2] if l.startswith("#")]
        head.append("# columns kept by tests/regression/compare_ensembles.py --trim: the ones the CI regression compares")
        body = "\n".join(trimmed_rows(f))
        (dst / f.name).write_text("\n".join(head + ["# " + " ".join(PROFILE_COLUMNS)]) + "\n" + body + "\n")
    for name in ("cases.dat", "energies.dat"):
        (dst / name).write_text((Path(src) / name).read_text())


def differing_tables(new, stored):
    """The tables of `stored` whose rows `new` does not reproduce exactly."""
    names = sorted(p.name for p in Path(stored).glob("*.dat"))
    return [n for n in names if not (Path(new) / n).exists() or trimmed_rows(Path(new) / n) != trimmed_rows(Path(stored) / n)]


def main(argv):
    if argv and argv[0] == "--trim":
        trim(argv[1], argv[2])
        return 0
    expect, same_as, series, dirs = "pass", None, [], []
    it = iter(argv)
    for a in it:
        if a == "--expect":
            expect = next(it)
        elif a == "--identical-to":
            same_as = next(it)
        elif a == "--series":
            series.append(next(it))
        else:
            dirs.append(a)
    ref_dir, new_dir = dirs
    ref, new = ensemble(ref_dir), ensemble(new_dir)
    lines = compare(ref, new, series or sorted(ref[0]))
    for label, text, ok in lines:
        print(f"{'ok  ' if ok else 'NONE' if ok is None else 'FAIL'} {label:14s} {text}")
    beyond = [label for label, _, ok in lines if ok is False]
    broken = [label for label, _, ok in lines if ok is None]
    print(f"thresholds: chi2/point <= {THRESHOLDS['chi2']:g}, worst |t| <= {THRESHOLDS['worst']:g}, scalar |t| <= "
          f"{THRESHOLDS['scalar']:g}; {len(beyond)} of {len(lines)} checks beyond them")
    if same_as is not None:
        diff = differing_tables(new_dir, same_as)
        print("trajectories: identical to the stored runs (deviation exactly 0)" if not diff else
              f"trajectories: {len(diff)} tables differ from the stored runs ({', '.join(diff[:4])}"
              f"{', ...' if len(diff) > 4 else ''}); the statistics above decide")
    if broken:
        print(f"FAIL: checks that could not be made: {', '.join(broken)}")
        return 1
    if expect == "differ":
        if beyond:
            print(f"the planted fault is detected by: {', '.join(beyond)}")
            return 0
        print("FAIL: the planted fault was not detected")
        return 1
    return 1 if beyond else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
