#!/usr/bin/python3
"""ctest results.publish_by_figure: figures/publish.py publishes figure by figure, and refuses what is not current.

On hand-made figure folders (tables, stand-in PNG/PDF) in a scratch copy of the layout it reads: publishing
fig-4 then fig-5 keeps both; republishing fig-4 replaces fig-4 alone; claims.md names the figures absent;
PROVENANCE.toml reads back with one table per figure. Refused with exit 2 and the file named: a row of
another physics version, a missing plot, a results folder of another physics version or tier. Each
refusal leaves the published folder as it was.
Usage: publish_test.py VIBROCHUTE SOURCE_DIR
"""
import re
import shutil
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path

HEADER = ('# series k theta A f S Gamma Q Q_se Q_n Q_n_se v_s v_s_se H H_se mean_vx mean_vx_se verdict stem '
          'case_id verdict_time steady physics cpu_seconds\n')


def engine_physics(binary):
    return int(re.search(r"physics (\d+)", subprocess.run([binary, "--version"], capture_output=True, text=True,
                                                          check=True).stdout).group(1))


def make_figure(root, tier, fig, physics, marker):
    d = root / "figures" / "data" / tier / fig
    d.mkdir(parents=True, exist_ok=True)
    (d / "cases.dat").write_text(f"# {marker}\n# figure {fig}, tier {tier}, vibrochute test\n" + HEADER +
                                 f"fixed 1 26.0 0 0 0 0 100 1 NaN NaN 0 0 10 0.1 1.4 0.01 steady fixed-1 x 300 1 {physics} 36.0\n")
    (d / "fixed-1.profile.dat").write_text("# z vx\n1.75 1.0\n")
    (d / "fixed-1.phase.dat").write_text("# not published: read by no script\n")
    out = root / "figures" / "out" / tier
    out.mkdir(parents=True, exist_ok=True)
    for ext in ("png", "pdf"):
        (out / f"{fig}.{ext}").write_text(marker)


def publish(root, binary, tier, *figs):
    return subprocess.run([sys.executable, "figures/publish.py", binary, tier, *figs], cwd=root,
                          capture_output=True, text=True)


def check(cond, msg):
    if not cond:
        print(f"FAIL: {msg}")
        sys.exit(1)


def main():
    binary, src = str(Path(sys.argv[1]).resolve()), Path(sys.argv[2])
    physics = engine_physics(binary)
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        shutil.copytree(src / "figures", root / "figures", ignore=shutil.ignore_patterns("data", "out", "reference"))
        res = root / "results" / "paper"
        make_figure(root, "paper", "fig-4", physics, "first")
        make_figure(root, "paper", "fig-5", physics, "first")
        r = publish(root, binary, "paper", "fig-4")
        check(r.returncode == 0, f"publishing fig-4: {r.stderr}")
        r = publish(root, binary, "paper", "fig-5")
        check(r.returncode == 0, f"publishing fig-5: {r.stderr}")
        prov = tomllib.loads((res / "PROVENANCE.toml").read_text())
        check(prov["figures"] == ["fig-4", "fig-5"], f"figures after two publications: {prov['figures']}")
        check(prov["physics_version"] == physics and prov["tier"] == "paper", "top-level provenance")
        check(set(prov["figure"]) == {"fig-4", "fig-5"} and prov["figure"]["fig-4"]["rows"] == 1 and
              prov["figure"]["fig-4"]["cpu_hours"] == 0.01, f"per-figure provenance: {prov['figure']}")
        check((res / "fig-4" / "fixed-1.profile.dat").exists() and not (res / "fig-4" / "fixed-1.phase.dat").exists(),
              "the tables a script reads are copied, the others not")
        claims = (res / "claims.md").read_text()
        check("fig-8 is not in" in claims and "fig-4 is not in" not in claims, "claims.md names the absent figures")

        make_figure(root, "paper", "fig-4", physics, "second")
        shutil.rmtree(root / "figures" / "data" / "paper" / "fig-5")  # gone from the tier: stays published
        r = publish(root, binary, "paper", "fig-4")
        check(r.returncode == 0, f"republishing fig-4: {r.stderr}")
        check("second" in (res / "fig-4" / "cases.dat").read_text(), "republishing replaces the figure")
        check("first" in (res / "fig-5" / "cases.dat").read_text(), "republishing one figure keeps the others")

        before = {p: p.read_bytes() for p in res.rglob("*") if p.is_file()}

        def refused(why, r, names):
            check(r.returncode == 2 and names in r.stderr, f"{why}: rc {r.returncode}, {r.stderr!r}")
            check({p: p.read_bytes() for p in res.rglob("*") if p.is_file()} == before, f"{why}: results changed")

        make_figure(root, "paper", "fig-6", physics + 1, "old physics")
        refused("a row of another physics version", publish(root, binary, "paper", "fig-6"), "fig-6/cases.dat")
        make_figure(root, "paper", "fig-6", physics, "no plot")
        (root / "figures" / "out" / "paper" / "fig-6.pdf").unlink()
        refused("a missing plot", publish(root, binary, "paper", "fig-6"), "fig-6.pdf")
        make_figure(root, "smoke", "fig-6", physics, "smoke")
        refused("another tier", subprocess.run([sys.executable, "figures/publish.py", binary, "smoke", "fig-6", "--to",
                                                str(res)], cwd=root, capture_output=True, text=True), "key 'tier'")
        text = (res / "PROVENANCE.toml").read_text()
        (res / "PROVENANCE.toml").write_text(text.replace(f"physics_version = {physics}", f"physics_version = {physics + 1}", 1))
        before = {p: p.read_bytes() for p in res.rglob("*") if p.is_file()}
        make_figure(root, "paper", "fig-6", physics, "current")
        refused("a results folder of another physics version", publish(root, binary, "paper", "fig-6"), "PROVENANCE.toml")
        check_parts(binary, src, physics)
    print(f"results.publish_by_figure: published by figure, republished one, 4 refusals, fig-8 merged from two parts "
          f"(physics version {physics})")


def make_part(root, physics, rows, marker):
    """fig-8's tables of one part (as `make fig-8 WHERE=...` writes them): the manifest's series sizes, its rows."""
    d = root / "figures" / "data" / "paper" / "fig-8"
    if d.exists():
        shutil.rmtree(d)
    d.mkdir(parents=True)
    body = "".join(f"{series} {k} {theta} {A} {f} {S} 10 {Q} 1 {Qn} 0.1 0 0 10 0.1 1.4 0.01 steady {series}-{k} "
                   f"id{series}{k} 300 1 {physics} 36.0\n" for series, k, theta, A, f, S, Q, Qn in rows)
    (d / "cases.dat").write_text(f"# {marker}\n# figure fig-8, tier paper, vibrochute test\n" + HEADER + body)
    (d / "figure.gp").write_text("tier = 'paper'\nversion = 'test'\nn_extra = 12\nn_fixed = 3\nn_sweep = 105\n")
    out = root / "figures" / "out" / "paper"
    out.mkdir(parents=True, exist_ok=True)
    for ext in ("png", "pdf"):
        (out / f"fig-8.{ext}").write_text(marker)


def check_parts(binary, src, physics):
    """A figure published part by part (--merge): rows merged by stem, the figure redrawn from the merge."""
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        shutil.copytree(src / "figures", root / "figures", ignore=shutil.ignore_patterns("data", "out", "reference"))
        res = root / "results" / "paper"

        def part(where, rows, marker):
            make_part(root, physics, rows, marker)
            return subprocess.run([sys.executable, "figures/publish.py", binary, "paper", "fig-8", "--merge", where],
                                  cwd=root, capture_output=True, text=True)

        r = part("gravity.angle=23", [("fixed", 1, 23, 0, 0, 0, 100, 1), ("sweep", 1, 23, 0.1, 1, 0.39, 120, 1.2)], "a")
        check(r.returncode == 0, f"publishing the first part: {r.stderr}")
        r = part("gravity.angle=26", [("fixed", 2, 26, 0, 0, 0, 400, 1), ("sweep", 36, 26, 0.1, 1, 0.39, 800, 2.0)], "b")
        check(r.returncode == 0, f"publishing the second part: {r.stderr}")
        r = part("gravity.angle=23", [("fixed", 1, 23, 0, 0, 0, 100, 1), ("sweep", 1, 23, 0.1, 1, 0.39, 150, 1.5)], "c")
        check(r.returncode == 0, f"republishing the first part: {r.stderr}")
        stems = [line.split()[18] for line in (res / "fig-8" / "cases.dat").read_text().splitlines()
                 if not line.startswith("#")]
        check(stems == ["fixed-1", "fixed-2", "sweep-1", "sweep-36"], f"merged rows, in series order: {stems}")
        sweep1 = [line for line in (res / "fig-8" / "cases.dat").read_text().splitlines() if "sweep-1 " in line][0]
        check(sweep1.split()[7] == "150", f"a part republished replaces its rows: {sweep1}")
        png = (res / "figures" / "fig-8.png").read_bytes()
        check(png[:8] == b"\x89PNG\r\n\x1a\n", "the figure is redrawn from the merged table, not copied from the part")
        prov = tomllib.loads((res / "PROVENANCE.toml").read_text())["figure"]["fig-8"]
        check(prov["rows"] == 4 and prov["parts"] == ["gravity.angle=23", "gravity.angle=26"],
              f"provenance of a figure published in parts: {prov}")


if __name__ == "__main__":
    main()
