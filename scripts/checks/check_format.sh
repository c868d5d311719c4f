#!/usr/bin/env bash
# Fails if any tracked C++ source differs from the checked-in .clang-format.
# Usage: scripts/checks/check_format.sh [clang-format]   (exit 77 = skipped: no clang-format)
set -u
cd "$(dirname "$0")/../.."
fmt=${1:-clang-format}
command -v "$fmt" >/dev/null 2>&1 || { echo "clang-format not found: skipped"; exit 77; }
files=$(git ls-files '*.cpp' '*.hpp' '*.cc' '*.h' 2>/dev/null)
[ -n "$files" ] || files=$(find src include apps tests bench python -name '*.cpp' -o -name '*.hpp' 2>/dev/null)
bad=0
for f in $files; do
  [ -f "$f" ] || continue
  if ! "$fmt" --dry-run -Werror "$f" >/dev/null 2>&1; then echo "not formatted: $f"; bad=$((bad + 1)); fi
done
[ $bad -eq 0 ] && echo "all sources formatted" || echo "$bad file(s) differ: run clang-format -i on them"
exit $((bad > 0))
