#!/bin/bash
# ctest house.clang_format: every C++ source of engine/ and tests/ is as clang-format (.clang-format,
# Debian's clang-format 14) writes it; `make format` rewrites them. Fails naming the files.
# Usage: check_format.sh SOURCE_DIR
set -u
cd "$1" || exit 1
if ! command -v clang-format >/dev/null; then
  echo "clang-format is not installed (make deps installs it)"
  exit 1
fi
# One clang-format per core over all the files; its diagnostics name each file it would change.
out=$(find engine tests \( -name '*.cpp' -o -name '*.hpp' \) -print0 |
  xargs -0 -n 40 -P "$(nproc)" clang-format --dry-run -Werror 2>&1)
if [ -n "$out" ]; then
  echo "not formatted (run make format):"
  grep -oP '^[^:\s]+\.[ch]pp(?=:\d+:\d+: )' <<<"$out" | sort -u
  exit 1
fi
echo "house.clang_format: every C++ source of engine/ and tests/ is formatted ($(clang-format --version))"
