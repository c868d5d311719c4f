#!/usr/bin/env bash
# Fails if a library header or source includes a layer it may not see (docs/architecture.md,
# "Layers": model <- {activation, analysis} <- optim <- experiments; common/ is part of the
# model layer, and analysis sees only model). Checks public headers, sources and private
# headers of every layer, sub-folders included (src/experiments/mpi), and the front ends (apps/,
# python/src/), which see only the request layer: experiments/ and common/.
set -u
cd "$(dirname "$0")/.."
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
[ $bad -eq 0 ] &&
  echo "layers point one way: model <- {activation, analysis} <- optim <- experiments <- front ends"
exit $bad
