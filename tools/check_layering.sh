#!/usr/bin/env bash
# The library order is one way (docs/architecture.md): a module may include only the modules
# below it. Fails listing every include that goes the wrong way.
set -euo pipefail
cd "$(dirname "$0")/.."
declare -A allowed=(
  [core]="core"
  [config]="core config"
  [mesh]="core mesh"
  [cfd]="core mesh cfd"
  [dem]="core mesh dem"
  [io]="core mesh dem io"
  [coupling]="core mesh dem cfd coupling"
  [app]="core config mesh dem cfd coupling io app"
)
bad=0
for module in "${!allowed[@]}"; do
  [ -d "src/$module" ] || continue
  while IFS= read -r line; do
    file=${line%%:*}
    dep=$(sed -E 's/.*#include "([a-z_]+)\/.*/\1/' <<<"$line")
    if ! grep -qw "$dep" <<<"${allowed[$module]}"; then
      echo "layering: $file includes $dep/, but $module may use only: ${allowed[$module]}"
      bad=1
    fi
  done < <(grep -rHE '^#include "[a-z_]+/' "src/$module" || true)
done
[ $bad -eq 0 ] && echo "layering: ok"
exit $bad
