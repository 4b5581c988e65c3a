#!/usr/bin/env bash
# Runs the regression cases (campaigns/regression.toml, tier ci) from scratch in WORK with the given
# binary, reduces them, and either compares the curves with figures/reference/regression/ (mode
# compare, used by `make test`) or stores them there (mode store, `make references`).
set -euo pipefail
bin=$1 src=$2 work=$3 mode=${4:-compare}
py=/usr/bin/python3
rm -rf "$work" && mkdir -p "$work"
cd "$work"
"$bin" campaign plan "$src/campaigns/regression.toml" --tier ci --tiers "$src/campaigns/tiers.toml" \
  --root runs --makefile plan.mk
for toml in runs/bases/*.toml; do "$bin" base "$toml" --set run.progress=off --out "${toml%.toml}.h5"; done
pids=()
for dir in runs/ci/*/; do "$bin" campaign run-case "${dir%/}" & pids+=($!); done
for p in "${pids[@]}"; do wait "$p"; done
"$bin" campaign data "$src/campaigns/regression.toml" --tier ci --tiers "$src/campaigns/tiers.toml" --root runs --to data
ref="$src/figures/reference/regression"
if [ "$mode" = store ]; then
  rm -rf "$ref" && mkdir -p "$ref"
  cp data/*.profile.dat data/cases.dat "$ref/"
  { echo "reference curves of campaigns/regression.toml at tier ci"
    echo "made $(date -u +%FT%TZ) by $("$bin" --version) on $(uname -m), $(nproc) cores"
    echo "regenerate with: make references"; } > "$ref/PROVENANCE"
  echo "stored $(ls "$ref"/*.profile.dat | wc -l) reference curves in $ref"
else
  "$py" "$src/tests/regression/compare_curves.py" "$ref" data
fi
