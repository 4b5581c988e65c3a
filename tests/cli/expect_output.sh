#!/usr/bin/env bash
# expect_output.sh PATTERN COMMAND...: runs COMMAND, shows its output, and passes only when it exits 0
# AND its output holds a line matching PATTERN (grep -E). CTest's PASS_REGULAR_EXPRESSION alone
# would ignore the exit code.
set -uo pipefail
pattern=$1
shift
log=$(mktemp)
"$@" >"$log" 2>&1
rc=$?
cat "$log"
if [ $rc -ne 0 ]; then
  echo "expect_output: '$1' exited $rc"
elif ! grep -Eq "$pattern" "$log"; then
  echo "expect_output: no line matches '$pattern'"
  rc=1
fi
rm -f "$log"
exit $rc
