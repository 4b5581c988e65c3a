#!/usr/bin/env bash
# Redraws every figure from published tables, without simulating (`make results`, results.published).
# Usage: figures/draw_results.sh RESULTS_DIR OUT_DIR  (e.g. results/paper figures/out)
set -euo pipefail
results=$1 out=$2
[ -f "$results/PROVENANCE.toml" ] || { echo "error: $results/PROVENANCE.toml: no published results (make publish FIDELITY=paper)" >&2; exit 2; }
mkdir -p "$out"
n=0
for dir in "$results"/*/; do
  fig=$(basename "$dir")
  [ -f "$dir/cases.dat" ] || continue
  [ -f "figures/$fig.gp" ] || { echo "error: $dir: no figures/$fig.gp draws it" >&2; exit 2; }
  gnuplot -e "data='${dir%/}'; out='$out/$fig'" "figures/$fig.gp"
  [ -s "$out/$fig.png" ] || { echo "error: figures/$fig.gp drew no $out/$fig.png" >&2; exit 1; }
  echo "[result] $out/$fig.png"
  n=$((n + 1))
done
[ "$n" -gt 0 ] || { echo "error: $results holds no figure tables" >&2; exit 1; }
/usr/bin/python3 figures/claims.py "$results" --out "$out/claims.md" > /dev/null
echo "[results] $n figures and $out/claims.md from $results"
