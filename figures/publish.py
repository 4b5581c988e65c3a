#!/usr/bin/python3
"""Publish a tier's reduced results into the repository (`make publish FIDELITY=paper [FIGS=...]`).

Usage: figures/publish.py VIBROCHUTE TIER FIGURE... [--to results/paper]
Copies each named figure's tables (figures/data/<tier>/<figure>/: cases.dat, figure.gp, and the tables
its figures/<figure>.gp and claims.py read: profiles, Bagnold fits, time series, verdicts; small text)
and its PNG and PDF (figures/out/<tier>/) into the results folder, replacing that figure's earlier
publication and keeping the other figures already there: a campaign too long for one sitting is
published figure by figure. Then claims.md is evaluated afresh from everything published (claims of
figures not yet there say so), and PROVENANCE.toml records, per figure, the git hash, engine and physics
versions, date, machine, the runs' CPU time and the campaign's logged wall times.
A part of a figure (`make fig-8 FIDELITY=paper WHERE=gravity.angle=23`, then `make publish ... WHERE=...`,
which passes --merge): the part's rows replace the published rows of the same stem (<series>-<k>, the
same in every part) in cases.dat, the others stay, the part's per-case tables are added, and the figure
is redrawn from the merged table; PROVENANCE.toml lists the parts published.
Refused (exit 2, naming the file): a figure whose tables or plots are missing, a run of another physics
version than the engine's, a results folder published with another physics version (remove it and
publish every figure anew) or of another tier.
"""
import argparse
import datetime
import os
import platform
import re
import shutil
import subprocess
import sys
import tomllib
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


def q(s):
    return '"' + str(s).replace("\\", "\\\\").replace('"', '\\"') + '"'


def check_figure(data, out, fig, tier, physics):
    """The figure's rows: (count, CPU seconds, rows sampled without a steady verdict). Exits on a fault."""
    table = data / fig / "cases.dat"
    if not table.exists():
        fail(f"{table}: missing (run `make {fig} FIDELITY={tier}` first)")
    for ext in ("png", "pdf"):
        if not (out / f"{fig}.{ext}").exists():
            fail(f"{out / f'{fig}.{ext}'}: missing (run `make {fig} FIDELITY={tier}`)")
    cpu, rows, unsteady = 0.0, 0, 0
    for row in read_table(table):
        if int(row.get("physics", 0)) != physics:
            fail(f"{table}: case {row['case_id']} was run with physics version {int(row.get('physics', 0))}, "
                 f"the engine's is {physics}: rerun it (make {fig} FIDELITY={tier})")
        c = row.get("cpu_seconds", 0.0)
        cpu += c if isinstance(c, float) and c == c else 0.0
        rows += 1
        unsteady += int(row.get("steady", 0)) == 0 and row["series"] != "fixed" and row["verdict"] != "steady"
    return rows, cpu, unsteady


def merge_cases(old, new):
    """cases.dat of a figure with a part merged in: the part's header; its rows replace the rows of the
    same stem (<series>-<k>), the other published rows stay; rows in series order, then k."""
    header = [line for line in new.splitlines() if line.startswith("#")]
    names = header[-1][1:].split()
    stem, series, k = names.index("stem"), names.index("series"), names.index("k")
    rows = {}
    order = []
    for text in (old, new):
        for line in text.splitlines():
            cells = line.split()
            if line.startswith("#") or len(cells) != len(names):
                continue
            rows[cells[stem]] = line
            if cells[series] not in order:
                order.append(cells[series])
    body = sorted(rows.values(), key=lambda line: (order.index(line.split()[series]), int(line.split()[k])))
    return "\n".join(header + body) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("vibrochute")
    ap.add_argument("tier")
    ap.add_argument("figures", nargs="+")
    ap.add_argument("--to", default=None)
    ap.add_argument("--merge", metavar="PART", default=None,
                    help="the figures' tables are a part (its --where, e.g. 'gravity.angle=23'): merge them in")
    a = ap.parse_args()
    to = Path(a.to or f"results/{a.tier}")
    version, git_hash, physics = engine_versions(a.vibrochute)
    data, out = Path("figures/data") / a.tier, Path("figures/out") / a.tier
    prov_file = to / "PROVENANCE.toml"
    published = {}
    if prov_file.exists():
        try:
            old = tomllib.loads(prov_file.read_text())
        except tomllib.TOMLDecodeError as e:
            fail(f"{prov_file}: not readable TOML ({e}): remove {to} and publish every figure anew")
        if old.get("physics_version") != physics:
            fail(f"{prov_file}: published with physics version {old.get('physics_version')}, the engine's is {physics}: "
                 f"remove {to} and publish every figure anew from runs of this version")
        if old.get("tier") != a.tier:
            fail(f"{prov_file}: key 'tier': holds tier {old.get('tier')}, not {a.tier}")
        published = old.get("figure", {})
    counts = {fig: check_figure(data, out, fig, a.tier, physics) for fig in a.figures}  # all checked before any copy
    if a.merge is not None:
        for fig in a.figures:
            if (to / fig / "cases.dat").exists():
                check_figure(to, to / "figures", fig, a.tier, physics)

    log = Path("runs") / a.tier / "campaign-times.log"
    walls = log.read_text().strip().splitlines() if log.exists() else []
    dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], capture_output=True,
                           text=True).stdout.strip() != ""
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    (to / "figures").mkdir(parents=True, exist_ok=True)
    for fig in a.figures:
        # What the figure's script and claims.py read (the per-phase tables are large and read by neither).
        wanted = set(re.findall(r"\.([a-z]+)\.dat", Path(f"figures/{fig}.gp").read_text())) | {"profile", "bagnold"}
        merged = a.merge is not None and (to / fig / "cases.dat").exists()
        old_table = (to / fig / "cases.dat").read_text() if merged else None
        if (to / fig).exists() and not merged:
            shutil.rmtree(to / fig)
        (to / fig).mkdir(exist_ok=True)
        for f in sorted((data / fig).iterdir()):
            m = re.match(r".*\.([a-z]+)\.dat$", f.name)
            if f.name in ("cases.dat", "figure.gp", "snapshot.dat") or (m and m.group(1) in wanted):
                shutil.copy2(f, to / fig / f.name)
        if merged:
            (to / fig / "cases.dat").write_text(merge_cases(old_table, (data / fig / "cases.dat").read_text()))
            # Quietly: the part's angles not yet run draw nothing, with a warning each.
            drawn = subprocess.run(["gnuplot", "-e", f"data='{to / fig}'; out='{to / 'figures' / fig}'",
                                    f"figures/{fig}.gp"], capture_output=True, text=True)
            if drawn.returncode != 0:
                fail(f"figures/{fig}.gp on the merged {to / fig / 'cases.dat'}: {drawn.stderr.strip()}")
            rows, cpu, unsteady = check_figure(to, to / "figures", fig, a.tier, physics)
        else:
            for ext in ("png", "pdf"):
                shutil.copy2(out / f"{fig}.{ext}", to / "figures" / f"{fig}.{ext}")
            rows, cpu, unsteady = counts[fig]
        before = published.get(fig, {}) if a.merge is not None else {}
        parts = before.get("parts", []) + ([a.merge] if a.merge is not None and a.merge not in before.get("parts", []) else [])
        times = before.get("campaign_wall_times", [])
        published[fig] = {
            "engine_version": version, "git_hash": git_hash, "git_dirty": dirty, "published_utc": now,
            "machine": f"{platform.node()}: {os.cpu_count()} cores, {cpu_model()}",
            "rows": rows, "cpu_hours": round(cpu / 3600, 3), "rows_without_steady_verdict": unsteady,
            "campaign_wall_times": times + [w for w in walls if re.search(rf"(: |\s){re.escape(fig)}(\s|$)", w)
                                            and w not in times],
            "parts": parts,
        }

    # The claims, evaluated from what is published now (claims.py says which figures are absent).
    subprocess.run([sys.executable, str(Path(__file__).with_name("claims.py")), str(to), "--out", str(to / "claims.md")],
                   check=True, capture_output=True)
    names = sorted(published)
    prov = [
        "# Provenance of the published results (figures/publish.py). Redraw them: make results.",
        f"tier = {q(a.tier)}",
        f"physics_version = {physics}",
        f"figures = [{', '.join(q(f) for f in names)}]",
        f"cpu_hours = {sum(published[f]['cpu_hours'] for f in names):.2f}  # per figure, summed: a case shared by figures counts in each",
    ]
    for fig in names:
        p = published[fig]
        prov += ["", f"[figure.{q(fig)}]"]
        for k in ("engine_version", "git_hash", "git_dirty", "published_utc", "machine", "rows", "cpu_hours",
                  "rows_without_steady_verdict"):
            v = p.get(k)
            prov.append(f"{k} = {('true' if v else 'false') if isinstance(v, bool) else (v if isinstance(v, (int, float)) else q(v))}")
        prov.append("campaign_wall_times = [" + ", ".join(q(w) for w in p.get("campaign_wall_times", [])) + "]")
        if p.get("parts"):
            prov.append("parts = [" + ", ".join(q(w) for w in p["parts"]) + "]  # published part by part (WHERE)")
    prov_file.write_text("\n".join(prov) + "\n")
    tomllib.loads(prov_file.read_text())  # what was written reads back
    print(f"[publish] {to}: {', '.join(a.figures)} published; {len(names)} figures there; claims.md, PROVENANCE.toml")


if __name__ == "__main__":
    main()
