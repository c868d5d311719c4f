#!/usr/bin/env bash
# Shows that scripts/checks/check_layers.sh fails where it should: on a copy of the tree, a front end
# (apps/, python/src/) that includes a model/ or analysis/ header or calls an algorithm
# (compute_basin, genetic_search, ...), and a library layer that includes a layer above it, are
# each reported, and the untouched copy passes.
set -u
cd "$(dirname "$0")/../.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp -r include src apps scripts "$tmp"/
mkdir -p "$tmp/python" && cp -r python/src "$tmp/python/"
check() { (cd "$tmp" && bash scripts/checks/check_layers.sh) >"$tmp/out" 2>&1; }
fail=0
if ! check; then
  echo "the untouched tree fails:"; cat "$tmp/out"; fail=1
fi
# One case: `line` appended to `file` on the copy must fail the check with a report matching
# `expected`; the copy is restored after.
expect_caught() {
  local file=$1 line=$2 expected=$3
  cp "$tmp/$file" "$tmp/$file.orig"
  echo "$line" >>"$tmp/$file"
  if check; then
    echo "not caught: $file with $line"; fail=1
  elif ! grep -q "$expected" "$tmp/out"; then
    echo "caught but not named: $file with $line:"; cat "$tmp/out"; fail=1
  fi
  mv "$tmp/$file.orig" "$tmp/$file"
}
# An include of a layer the file may not see (file, header).
while read -r file header; do
  expect_caught "$file" "#include \"hopper/$header\"" "$file.*includes hopper/${header%%/*}/"
done <<'CASES'
apps/cmd_lim.cpp model/simulator.hpp
apps/cli_common.hpp analysis/lim.hpp
python/src/commands.cpp analysis/verified_lim.hpp
python/src/bindings.hpp optim/genetic_search.hpp
src/analysis/lim.cpp activation/nodal_profile.hpp
include/hopper/model/state.hpp experiments/controller.hpp
CASES
# A front end calling an algorithm (no include needed: the request headers bring the
# declarations).
while read -r file algorithm; do
  expect_caught "$file" "static void f() { (void)$algorithm(x); }" "$file calls $algorithm "
done <<'CASES'
apps/cmd_basin.cpp compute_basin
python/src/commands.cpp compute_basin
apps/cmd_ga.cpp genetic_search
python/src/studies.cpp simulate
CASES
[ $fail -eq 0 ] && echo "check_layers.sh catches every case"
exit $fail
