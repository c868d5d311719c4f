#!/usr/bin/env bash
# Fails if a library header or source includes a layer it may not see (docs/architecture.md,
# "Layers": model <- {activation, analysis} <- optim <- experiments; common/ is part of the
# model layer, and analysis sees only model). Checks public headers, sources and private
# headers of every layer, sub-folders included (src/experiments/mpi), and the front ends (apps/,
# python/src/), which see only the request layer: experiments/ and common/.
set -u
cd "$(dirname "$0")/../.."
# The layers each layer may include (itself included), in $ALLOWED (no subshell: this runs
# once per include).
allowed() {
  case $1 in
    common | model) ALLOWED="common model" ;;
    activation) ALLOWED="common model activation" ;;
    analysis) ALLOWED="common model analysis" ;;
    optim) ALLOWED="common model activation analysis optim" ;;
    experiments) ALLOWED="common model activation analysis optim experiments" ;;
    frontend) ALLOWED="common experiments" ;;
    *) ALLOWED="" ;;
  esac
}
bad=0
files=$(find include/hopper src apps python/src -name '*.hpp' -o -name '*.cpp' | sort)
# The layer of a file, in $LAYER: the front ends', or the folder under include/hopper/ or src/.
layer_of() {
  case $1 in
    apps/* | python/src/*) LAYER=frontend ;;
    include/hopper/*) LAYER=${1#include/hopper/} && LAYER=${LAYER%%/*} ;;
    src/*) LAYER=${1#src/} && LAYER=${LAYER%%/*} ;;
    *) LAYER="" ;;
  esac
}
for f in $files; do
  layer_of "$f"
  layer=$LAYER
  allowed "$layer"
  if [ -z "$ALLOWED" ]; then
    echo "layering: $f is in no layer ($layer)"
    bad=1
  fi
done
# Every include of a hopper/<layer>/ header, one grep over all files ("file:#include ...").
while IFS= read -r hit; do
  f=${hit%%:*}
  inc=${hit##*\"hopper/}
  inc=${inc%/}
  layer_of "$f"
  layer=$LAYER
  allowed "$layer"
  case " $ALLOWED " in
    *" $inc "*) ;;
    *)
      echo "layering: $f ($layer) includes hopper/$inc/"
      bad=1
      ;;
  esac
done < <(grep -oHE '#include "hopper/[a-z_]+/' $files | sort -u)
# A front end neither includes nor *calls* an algorithm of the lower layers (it may see their
# result types through the request headers): the functions model/, activation/, analysis/ and
# optim/ declare whose names say they compute (compute_*, *_search, simulate*, next_apex*,
# apex_returns, scan_*, find_*, classify_*) are called from the request layer only (run_*).
algorithms=$(grep -ohE "\b(compute_[a-z0-9_]+|[a-z0-9_]+_search|simulate[a-z0-9_]*|next_apex[a-z0-9_]*|apex_returns|scan_[a-z0-9_]+|find_[a-z0-9_]+|classify_[a-z0-9_]+)\(" \
  include/hopper/model/*.hpp include/hopper/activation/*.hpp include/hopper/analysis/*.hpp \
  include/hopper/optim/*.hpp | tr -d '(' | sort -u)
calls="(^|[^A-Za-z0-9_.>:\"])($(echo $algorithms | tr ' ' '|'))\("
for f in $(find apps python/src -name '*.hpp' -o -name '*.cpp' | sort); do
  # Calls only: not a member (.f( ->f( ::f() of something else, not in a // comment or
  # at the start of a string (a docstring's signature line).
  for a in $(grep -vE '^\s*//' "$f" | grep -oE "$calls" | sed -E 's/^[^a-z_]*//; s/\($//' | sort -u); do
    echo "layering: $f calls $a (an algorithm: call it from a run_* of the request layer)"
    bad=1
  done
done
[ $bad -eq 0 ] &&
  echo "layers point one way: model <- {activation, analysis} <- optim <- experiments <- front ends; the front ends call no algorithm"
exit $bad
