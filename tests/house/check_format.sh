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
bad=()
while IFS= read -r -d '' f; do
  clang-format --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done < <(find engine tests \( -name '*.cpp' -o -name '*.hpp' \) -print0 | sort -z)
if [ "${#bad[@]}" -gt 0 ]; then
  printf 'not formatted (run make format): %s\n' "${bad[@]}"
  exit 1
fi
echo "house.clang_format: every C++ source of engine/ and tests/ is formatted ($(clang-format --version))"
