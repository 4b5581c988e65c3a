#!/bin/bash
# ctest slurm.task_script_shellcheck: the job-array scripts `vibrochute campaign slurm` writes — plain
# and chained — and the task body they embed (engine/campaign/slurm_task.sh) pass shellcheck.
# Usage: shellcheck_task_script.sh VIBROCHUTE SOURCE_DIR SCRATCH
set -eu
vibrochute=$1 src=$2 scratch=$3
if ! command -v shellcheck >/dev/null; then
  echo "shellcheck is not installed (make deps installs it)"
  exit 1
fi
rm -rf "$scratch" && mkdir -p "$scratch"
cd "$src"
shellcheck -s bash engine/campaign/slurm_task.sh
"$vibrochute" campaign slurm tests/slurm/campaign.toml --tier smoke --root "$scratch/runs" --dry-run >"$scratch/plain.sh"
"$vibrochute" campaign slurm tests/campaign/chain.toml --tier smoke --root "$scratch/runs" --chain fixed --dry-run \
  >"$scratch/chain.sh"
# A chained dry run prints one script per link position: check each on its own.
awk -v d="$scratch" '/^# ---- stage/ { n++; next } n { print > (d "/chain-" n ".sh") }' "$scratch/chain.sh"
count=0
for s in "$scratch/plain.sh" "$scratch"/chain-*.sh; do
  grep -q "flock" "$s" || { echo "FAIL: $s holds no task body"; exit 1; }
  shellcheck -s bash "$s"
  count=$((count + 1))
done
[ "$count" -ge 3 ] || { echo "FAIL: expected the plain script and at least two chain arrays, checked $count"; exit 1; }
echo "slurm.task_script_shellcheck: the task body and $count generated job-array scripts pass shellcheck"
