#!/usr/bin/env bash
# Fails if a library header or source includes a layer it may not see (docs/architecture.md,
# "Layers": model <- {activation, analysis} <- optim <- experiments; common/ is part of the
# model layer, and analysis sees only model). Checks public headers, sources and private
# headers of every layer, sub-folders included (src/experiments/mpi), and the front ends (apps/,
# python/src/), which see only the request layer: experiments/ and common/.
set -u
cd "$(dirname "$0")/../.."
# The layers each layer may include (itself included).
allowed() {
  case $1 in
    common | model) echo "common model" ;;
    activation) echo "common model activation" ;;
    analysis) echo "common model analysis" ;;
    optim) echo "common model activation analysis optim" ;;
    experiments) echo "common model activation analysis optim experiments" ;;
    frontend) echo "common experiments" ;;
    *) echo "" ;;
  esac
}
bad=0
files=$(find include/hopper src apps python/src -name '*.hpp' -o -name '*.cpp' | sort)
for f in $files; do
  case $f in
    apps/* | python/src/*) layer=frontend ;;
    *) layer=$(echo "$f" | sed -E 's@^(include/hopper|src)/([a-z_]+)/.*@\2@') ;;
  esac
  ok=$(allowed "$layer")
  if [ -z "$ok" ]; then
    echo "layering: $f is in no layer ($layer)"
    bad=1
    continue
  fi
  for inc in $(grep -oE '#include "hopper/[a-z_]+/' "$f" | sed -E 's@.*hopper/([a-z_]+)/@\1@' | sort -u); do
    case " $ok " in
      *" $inc "*) ;;
      *)
        echo "layering: $f ($layer) includes hopper/$inc/"
        bad=1
        ;;
    esac
  done
done
# A front end neither includes nor *calls* an algorithm of the lower layers (it may see their
# result types through the request headers): the functions model/, activation/, analysis/ and
# optim/ declare whose names say they compute (compute_*, *_search, simulate*, next_apex*,
# apex_returns, scan_*, find_*, classify_*) are called from the request layer only (run_*).
algorithms=$(grep -ohE "\b(compute_[a-z0-9_]+|[a-z0-9_]+_search|simulate[a-z0-9_]*|next_apex[a-z0-9_]*|apex_returns|scan_[a-z0-9_]+|find_[a-z0-9_]+|classify_[a-z0-9_]+)\(" \
  include/hopper/model/*.hpp include/hopper/activation/*.hpp include/hopper/analysis/*.hpp \
  include/hopper/optim/*.hpp | tr -d '(' | sort -u)
for f in $(find apps python/src -name '*.hpp' -o -name '*.cpp' | sort); do
  for a in $algorithms; do
    # Calls only: not a member (.f( ->f( ::f() of something else, not in a // comment or
    # at the start of a string (a docstring's signature line).
    if grep -vE '^\s*//' "$f" | grep -qE "(^|[^A-Za-z0-9_.>:\"])$a\("; then
      echo "layering: $f calls $a (an algorithm: call it from a run_* of the request layer)"
      bad=1
    fi
  done
done
[ $bad -eq 0 ] &&
  echo "layers point one way: model <- {activation, analysis} <- optim <- experiments <- front ends; the front ends call no algorithm"
exit $bad
