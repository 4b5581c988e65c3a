#!/usr/bin/env bash
# The accuracy-cost study in miniature (campaigns/accuracy-cost.toml at the smoke fidelity, what
# `make fig-cost FIDELITY=smoke` runs) from scratch in WORK: plans, pours the base, runs the cases
# two at a time, reduces, plots with figures/fig-cost.gp, and checks the cost table: a row per case,
# every knob of both scenes present, finite costs, the reference's own error exactly 0 and every
# other case's error finite and positive for Q.
set -euo pipefail
bin=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
cd "$work"
manifest="$src/campaigns/accuracy-cost.toml"
"$bin" campaign plan "$manifest" --tier smoke --tiers "$src/campaigns/tiers.toml" --root runs --makefile plan.mk
for toml in runs/bases/*.toml; do "$bin" base "$toml" --set run.progress=off --out "${toml%.toml}.h5"; done
ls -d runs/smoke/*/ | xargs -P 2 -I{} "$bin" campaign run-case {} > runs.log 2>&1 || { tail -30 runs.log; exit 1; }
"$bin" campaign data "$manifest" --tier smoke --tiers "$src/campaigns/tiers.toml" --root runs --to data
mkdir -p out
(cd "$src" && gnuplot -e "data='$work/data'; out='$work/out/fig-cost'" figures/fig-cost.gp)
test -s out/fig-cost.png && test -s out/fig-cost.pdf
cases=$(ls -d runs/smoke/*/ | wc -l)
awk -v cases="$cases" '
  /^#/ { next }
  { rows++; seen[$1 " " $2] = 1
    if (!($4 > 0)) { print "no cost: " $0; bad = 1 }
    if ($2 == "reference" && $5 != 0) { print "reference error not 0: " $0; bad = 1 }
    if ($2 != "reference" && !($5 > 0)) { print "Q error not finite and positive: " $0; bad = 1 } }
  END {
    if (rows != cases) { print rows " rows for " cases " cases"; bad = 1 }
    n = split("reference dt snapshots start_time skin tier", knobs, " ")
    for (s = 1; s <= 2; s++) for (k = 1; k <= n; k++) {
      key = (s == 1 ? "fixed" : "vibrated") " " knobs[k]
      if (!(key in seen)) { print "missing " key; bad = 1 } }
    if (bad) exit 1
    print "cost table: " rows " rows, every knob of both scenes" }' data/cost.dat
