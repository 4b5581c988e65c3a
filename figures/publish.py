#!/usr/bin/python3
"""Publish a tier's reduced results into the repository (`make publish FIDELITY=paper`).

Usage: figures/publish.py VIBROCHUTE TIER FIGURE... [--to results/paper]
Copies each figure's tables (figures/data/<tier>/<figure>/: cases.dat, figure.gp, and the tables its
figures/<figure>.gp and claims.py read: profiles, Bagnold fits, time series, verdicts; small text) and its PNG and PDF (figures/out/<tier>/), and
figures/out/claims.md, into the results folder, and writes PROVENANCE.toml there: git hash, engine and
physics versions, tier, date, machine, the runs' CPU time and the campaign's logged wall times. It
refuses (exit 2, naming the file) a figure whose tables are missing or whose runs were made with
another physics version than the engine's: results are published only whole and current.
"""
import argparse
import datetime
import os
import platform
import re
import shutil
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from claims import read_table  # noqa: E402


def fail(msg):
    print(f"error: {msg}", file=sys.stderr)
    sys.exit(2)


def engine_versions(binary):
    text = subprocess.run([binary, "--version"], capture_output=True, text=True, check=True).stdout.strip()
    m = re.match(r"(\S+) \((\w+)\), physics (\d+)", text)
    if not m:
        fail(f"{binary} --version: unexpected answer '{text}'")
    return m.group(1), m.group(2), int(m.group(3))


def cpu_model():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("vibrochute")
    ap.add_argument("tier")
    ap.add_argument("figures", nargs="+")
    ap.add_argument("--to", default=None)
    a = ap.parse_args()
    to = Path(a.to or f"results/{a.tier}")
    version, git_hash, physics = engine_versions(a.vibrochute)
    data, out = Path("figures/data") / a.tier, Path("figures/out") / a.tier
    claims = Path("figures/out/claims.md")
    cpu, cases, unsteady = 0.0, 0, 0
    for fig in a.figures:
        table = data / fig / "cases.dat"
        if not table.exists():
            fail(f"{table}: missing (run `make figures FIDELITY={a.tier}` first)")
        for ext in ("png", "pdf"):
            if not (out / f"{fig}.{ext}").exists():
                fail(f"{out / f'{fig}.{ext}'}: missing (run `make {fig} FIDELITY={a.tier}`)")
        for row in read_table(table):
            if int(row.get("physics", 0)) != physics:
                fail(f"{table}: case {row['case_id']} was run with physics version {int(row.get('physics', 0))}, "
                     f"the engine's is {physics}: rerun it (make figures FIDELITY={a.tier})")
            cpu += float(row.get("cpu_seconds", 0.0)) if row.get("cpu_seconds") == row.get("cpu_seconds") else 0.0
            cases += 1
            unsteady += int(row.get("steady", 0)) == 0 and row["series"] != "fixed" and row["verdict"] != "steady"
    if not claims.exists() or f"(tier: {a.tier})" not in claims.read_text()[:2000]:
        fail(f"{claims}: missing or not of tier {a.tier} (run `make claims FIDELITY={a.tier}`)")
    if to.exists():
        shutil.rmtree(to)
    (to / "figures").mkdir(parents=True)
    for fig in a.figures:
        # What the figure's script and claims.py read (the per-phase tables are large and read by neither).
        wanted = set(re.findall(r"\.([a-z]+)\.dat", Path(f"figures/{fig}.gp").read_text())) | {"profile", "bagnold"}
        (to / fig).mkdir()
        for f in sorted((data / fig).iterdir()):
            m = re.match(r".*\.([a-z]+)\.dat$", f.name)
            if f.name in ("cases.dat", "figure.gp", "snapshot.dat") or (m and m.group(1) in wanted):
                shutil.copy2(f, to / fig / f.name)
        for ext in ("png", "pdf"):
            shutil.copy2(out / f"{fig}.{ext}", to / "figures" / f"{fig}.{ext}")
    shutil.copy2(claims, to / "claims.md")
    log = Path("runs") / a.tier / "campaign-times.log"
    walls = log.read_text().strip().splitlines() if log.exists() else []
    dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], capture_output=True,
                           text=True).stdout.strip() != ""
    prov = [
        "# Provenance of the published results (figures/publish.py). Redraw: make results.",
        f'tier = "{a.tier}"',
        f'engine_version = "{version}"',
        f'git_hash = "{git_hash}"',
        f"git_dirty = {'true' if dirty else 'false'}",
        f"physics_version = {physics}",
        f'published_utc = "{datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")}"',
        f'machine = "{platform.node()}: {os.cpu_count()} cores, {cpu_model()}"',
        f"figures = [{', '.join(repr(f).replace(chr(39), chr(34)) for f in a.figures)}]",
        f"rows = {cases}  # cases.dat rows over all figures (a case shared by figures counts in each)",
        f"cpu_hours = {cpu / 3600:.2f}  # the rows' run CPU time summed (shared cases counted in each figure)",
        f"rows_without_steady_verdict = {unsteady}",
        "campaign_wall_times = [  # runs/<tier>/campaign-times.log: each `make` of the figures at this tier",
    ] + [f'  "{w}",' for w in walls] + ["]"]
    (to / "PROVENANCE.toml").write_text("\n".join(prov) + "\n")
    print(f"[publish] {to}: {len(a.figures)} figures, {cases} rows, claims.md, PROVENANCE.toml")


if __name__ == "__main__":
    main()
