#!/usr/bin/env bash
# Shows that a command's options are described once: on a copy of the tree, one field added to
# BasinRequest (a member in basin_request.hpp, a row of its table in basin_request.cpp: the
# only edit) appears in `hopper basin --help` and `--write-config`, in hopper.basin's
# signature and docstring and in the regenerated stub. It builds the copy's `hopper` and Python
# module (a few minutes with a warm ccache; not part of the test command, which keeps under
# 5 min), so it is run on demand:  bash scripts/checks/check_one_table_edit.sh
set -eu
cd "$(dirname "$0")/../.."
src=$(pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/hopper-one-edit.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
git archive HEAD | tar -x -C "$tmp"
cd "$tmp"
# The edit: a member and its row, nothing else.
sed -i 's|  std::string out;                       ///< the grid as tidy CSV; empty: not written|&\n  int probe_extra = 7;  ///< the added field|' \
  include/hopper/experiments/basin_request.hpp
sed -i 's|      {"out", "--out", T::text, \&R::out,|      {"probe_extra", "--probe-extra", T::integer, \&R::probe_extra, "an added field", "", 1, 9},\n&|' \
  src/experiments/basin_request.cpp
echo "the edit (every file that differs from the checkout):"
diff -rq "$src/include" include | sed 's/^/  /' || true
diff -rq "$src/src" src | sed 's/^/  /' || true
grep -q probe_extra include/hopper/experiments/basin_request.hpp src/experiments/basin_request.cpp
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3 \
  -DHOPPER_BUILD_TESTS=OFF -DHOPPER_BUILD_BENCH=OFF -DHOPPER_WITH_MPI=OFF >/dev/null
cmake --build build -j2 --target hopper hopper_python hopper_python_package >/dev/null
fail=0
expect() {  # expect WHAT TEXT-TO-FIND OUTPUT
  if grep -q -- "$2" <<<"$3"; then echo "ok: $1"; else echo "MISSING: $1"; fail=1; fi
}
expect "hopper basin --help" "--probe-extra" "$(build/hopper basin --help)"
expect "hopper basin --write-config" "probe-extra" "$(build/hopper basin --write-config)"
py() { PYTHONPATH=build/python /usr/bin/python3 -c "$1"; }
expect "hopper.basin's signature" "probe_extra: 'int' = 7" \
  "$(py 'import hopper, inspect; print(inspect.signature(hopper.basin))')"
expect "hopper.basin's docstring" "probe_extra : an added field" "$(py 'import hopper; print(hopper.basin.__doc__)')"
PYTHONPATH=build/python /usr/bin/python3 scripts/generators/make_stubs.py
expect "the stub" "probe_extra: int = \.\.\." "$(grep '^def basin' python/hopper/__init__.pyi)"
exit $fail
