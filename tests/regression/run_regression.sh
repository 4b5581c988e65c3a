#!/usr/bin/env bash
# The CI regression (tests/regression/README.md). Runs a manifest's cases from scratch in WORK with the
# given binary (at most nproc at once), reduces them, adds their window energies, then:
#   store           campaigns/regression.toml and tests/regression/null.toml -> figures/reference/regression/
#                   (`make references`; the reference ensembles and the null ensemble's own tables)
#   null            tests/regression/null.toml against the reference ensembles: must pass (regression.curves)
#   differ MANIFEST a planted fault (tests/regression/friction.toml, damping.toml): must be detected
set -euo pipefail
bin=$1 src=$2 work=$3 mode=${4:-null} manifest=${5:-}
py=/usr/bin/python3
ref="$src/figures/reference/regression"
here="$src/tests/regression"
rm -rf "$work" && mkdir -p "$work"
cd "$work"

# run_ensemble MANIFEST OUT: every case of MANIFEST at tier ci under runs/, its tables in OUT.
run_ensemble() {
  local m=$1 out=$2
  "$bin" campaign plan "$m" --tier ci --tiers "$src/campaigns/tiers.toml" --root runs --makefile plan.mk
  for toml in runs/bases/*.toml; do
    [ -f "${toml%.toml}.h5" ] || "$bin" base "$toml" --set run.progress=off --out "${toml%.toml}.h5"
  done
  "$bin" campaign list "$m" --tier ci --tiers "$src/campaigns/tiers.toml" --root runs | awk '{print $3}' |
    xargs -P "$(nproc)" -I{} "$bin" campaign run-case {}
  "$bin" campaign data "$m" --tier ci --tiers "$src/campaigns/tiers.toml" --root runs --to "$out"
  "$py" "$here/window_means.py" runs/ci "$out"
}

case "$mode" in
  store)
    run_ensemble "$src/campaigns/regression.toml" data
    run_ensemble "$here/null.toml" null
    "$py" "$here/compare_ensembles.py" data null  # the stored null must pass the stored reference
    rm -rf "$ref" && mkdir -p "$ref"
    "$py" "$here/compare_ensembles.py" --trim data "$ref"
    "$py" "$here/compare_ensembles.py" --trim null "$ref/null"
    { echo "reference ensembles of campaigns/regression.toml (and tests/regression/null.toml in null/) at tier ci"
      echo "made $(date -u +%FT%TZ) by $("$bin" --version) on $(uname -m), $(nproc) cores"
      echo "regenerate with: make references"; } > "$ref/PROVENANCE"
    echo "stored $(ls "$ref"/*.profile.dat | wc -l) reference and $(ls "$ref"/null/*.profile.dat | wc -l) null realisations in $ref"
    ;;
  null)
    run_ensemble "$here/null.toml" null
    "$py" "$here/compare_ensembles.py" "$ref" null --identical-to "$ref/null"
    ;;
  differ)
    run_ensemble "$manifest" planted
    series=$(awk -F'"' '/^name *=/ {print "--series " $2}' "$manifest")
    # shellcheck disable=SC2086
    "$py" "$here/compare_ensembles.py" "$ref" planted --expect differ $series
    ;;
  *) echo "run_regression.sh: unknown mode '$mode' (store | null | differ MANIFEST)" >&2; exit 2 ;;
esac
