#!/usr/bin/env bash
# results.published: the published results (results/paper/) are of the engine's physics version
# and `make results` draws every figure from them. Skips (77) while nothing is published.
# Usage: check_results.sh VIBROCHUTE SOURCE_DIR SCRATCH
set -euo pipefail
bin=$1 src=$2 scratch=$3
results=$src/results/paper
if [ ! -f "$results/PROVENANCE.toml" ]; then
  echo "no published results in $results yet (make publish FIDELITY=paper): nothing to check"
  exit 77
fi
engine=$("$bin" --version | sed -n 's/.*, physics \([0-9]*\)$/\1/p')
published=$(sed -n 's/^physics_version = \([0-9]*\).*/\1/p' "$results/PROVENANCE.toml")
if [ "$engine" != "$published" ]; then
  echo "FAIL: $results was made with physics version $published, the engine computes version $engine:" \
       "rerun the paper tier and publish it anew (README, Results)"
  exit 1
fi
figures=$(sed -n 's/^figures = \[\(.*\)\]/\1/p' "$results/PROVENANCE.toml" | tr -d '",')
rm -rf "$scratch" && mkdir -p "$scratch"
cd "$src"
figures/draw_results.sh "$results" "$scratch"
for f in $figures; do
  [ -s "$scratch/$f.png" ] || { echo "FAIL: make results drew no $f.png from $results"; exit 1; }
done
[ -s "$scratch/claims.md" ] || { echo "FAIL: no claims.md from $results"; exit 1; }
echo "results.published: physics version $engine; $(echo $figures | wc -w) figures and claims.md redrawn from $results"
