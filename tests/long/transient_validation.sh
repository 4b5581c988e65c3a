#!/usr/bin/env bash
# long.transient_validation (label long, opt-in: `make test-long`): the cheap transients against cold
# runs at the paper's dt. Runs what is missing of `make approach-validation FIDELITY=paper` (about
# 2.5 CPU-hours from nothing; cached runs in runs/paper are reused), then fails when any pair sampled
# after a steady verdict in both differs by more than 3 combined standard errors in Q, v_x, v_s or H.
# Usage: transient_validation.sh SOURCE_DIR
set -euo pipefail
cd "$1"
make --no-print-directory approach-validation FIDELITY=paper
/usr/bin/python3 figures/continuation_validation.py figures/data/paper runs/paper --check 3
