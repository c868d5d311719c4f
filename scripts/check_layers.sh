#!/usr/bin/env bash
# Fails if a library header or source includes a layer above its own (docs/architecture.md: model <-
# activation <- analysis <- optim <- experiments; common/ is part of the model layer).
set -u
cd "$(dirname "$0")/.."
rank() {
  case $1 in
    common | model) echo 0 ;;
    activation) echo 1 ;;
    analysis) echo 2 ;;
    optim) echo 3 ;;
    experiments) echo 4 ;;
    *) echo 99 ;;
  esac
}
bad=0
for f in include/hopper/*/*.hpp src/*/*.cpp; do
  [ -f "$f" ] || continue
  layer=$(echo "$f" | sed -E 's@^(include/hopper|src)/([a-z_]+)/.*@\2@')
  own=$(rank "$layer")
  for inc in $(grep -oE '#include "hopper/[a-z_]+/' "$f" | sed -E 's@.*hopper/([a-z_]+)/@\1@' | sort -u); do
    if [ "$(rank "$inc")" -gt "$own" ]; then
      echo "layering: $f ($layer) includes hopper/$inc/"
      bad=1
    fi
  done
done
[ $bad -eq 0 ] && echo "layers point one way: model <- activation <- analysis <- optim <- experiments"
exit $bad
