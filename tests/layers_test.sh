#!/usr/bin/env bash
# The layer rule holds on the source tree, and the check catches a breach:
# a copy of the tree whose core/ includes a renderer header must fail it.
set -euo pipefail
src=$1
"$src/tools/check_layers" "$src"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for layer in core deform renderer fish swim app; do cp -r "$src/$layer" "$tmp/"; done
printf '#include "renderer/ray_scene.h"\n' >> "$tmp/core/mesh.h"
if out=$("$src/tools/check_layers" "$tmp"); then
  echo "check_layers passed a tree where core/ includes renderer/"; exit 1
fi
grep -q 'core/mesh.h:[0-9]*: core/ includes renderer/' <<<"$out" || { echo "unexpected report: $out"; exit 1; }
echo "a breach is caught: $out"
