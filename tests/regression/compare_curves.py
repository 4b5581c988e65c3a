"""Compares a figure-data folder's profiles with the stored reference curves.

For each curve (v_x, phi, Q_x of each case) and each bin that both runs populate (at least 2 grains
on average, a finite positive error: the paper's 2 % display rule is not used here, because bins near
its threshold would flip in and out between machines), the deviation in units of the combined
standard error, z = (new - ref) / sqrt(se_new^2 + se_ref^2).
A curve passes when mean(z^2) <= 4 (chi^2 per point; batch-means errors of a short record are
themselves uncertain, so 1 is not expected exactly) and max |z| <= 6. Prints the worst deviation per
curve. Exit 1 on a failing curve or a missing file.
"""
import math
import sys
from pathlib import Path


def table(path):
    names, rows = None, []
    for line in Path(path).read_text().splitlines():
        if line.startswith("#"):
            words = line[1:].split()
            if words and words[0] == "z":  # the last comment line names the columns
                names = words
            continue
        if line.strip():
            rows.append([float(x) for x in line.split()])
    if names is None:
        raise SystemExit(f"{path}: no column-name line")
    return {name: [r[i] for r in rows] for i, name in enumerate(names)}


def compare(ref, new, quantity):
    zs = []
    at = {z: i for i, z in enumerate(new["z"])}
    for i, z in enumerate(ref["z"]):
        j = at.get(z)
        if j is None or ref["n"][i] < 2 or new["n"][j] < 2:
            continue
        se = math.hypot(ref[quantity + "_se"][i], new[quantity + "_se"][j])
        if se > 0 and math.isfinite(se) and math.isfinite(ref[quantity][i]) and math.isfinite(new[quantity][j]):
            zs.append(((new[quantity][j] - ref[quantity][i]) / se, z))
    return zs


def main(ref_dir, new_dir):
    failed = False
    curves = 0
    for ref_file in sorted(Path(ref_dir).glob("*.profile.dat")):
        curves += 1
        new_file = Path(new_dir) / ref_file.name
        if not new_file.exists():
            print(f"FAIL {ref_file.name}: no new curve {new_file}")
            failed = True
            continue
        ref, new = table(ref_file), table(new_file)
        for q in ("vx", "phi", "Qx"):
            zs = compare(ref, new, q)
            if len(zs) < 3:
                print(f"FAIL {ref_file.stem} {q}: only {len(zs)} comparable points")
                failed = True
                continue
            chi2 = sum(z * z for z, _ in zs) / len(zs)
            worst, at = max(zs, key=lambda p: abs(p[0]))
            ok = chi2 <= 4 and abs(worst) <= 6
            failed |= not ok
            print(f"{'ok  ' if ok else 'FAIL'} {ref_file.stem:12s} {q:4s} points {len(zs):3d}  "
                  f"chi2/point {chi2:6.2f}  worst {worst:+6.2f} sigma at z = {at:.2f} d")
    if curves == 0:
        print(f"FAIL: no reference curves in {ref_dir}")
        failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
