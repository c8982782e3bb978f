#!/usr/bin/env bash
# The layer rule holds on the source tree, and the check catches a breach:
# a copy of the tree whose core/ includes a renderer header must fail it, and
# so must one whose app/scene/ room includes a header of the app/jobs/ room
# or whose breach lies in a sub-folder of a layer.
set -euo pipefail
src=$1
"$src/tools/check_layers" "$src"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
breach() {  # FILE LINE-TO-ADD EXPECTED-REPORT
  local tree; tree=$(mktemp -d -p "$tmp")
  for layer in core deform renderer fish swim app; do cp -r "$src/$layer" "$tree/"; done
  mkdir -p "$(dirname "$tree/$1")"
  printf '%s\n' "$2" >> "$tree/$1"
  if out=$("$src/tools/check_layers" "$tree"); then
    echo "check_layers passed a tree where $1 has $2"; exit 1
  fi
  grep -q "$3" <<<"$out" || { echo "unexpected report: $out"; exit 1; }
  echo "a breach is caught: $out"
}
breach core/mesh.h '#include "renderer/ray_scene.h"' 'core/mesh.h:[0-9]*: core/ includes renderer/'
breach app/scene/csv_table.h '#include "app/jobs/render_job.h"' 'app/scene/csv_table.h:[0-9]*: app/scene/ includes app/jobs/'
breach fish/deeper/part.h '#include "swim/rig.h"' 'fish/deeper/part.h:1: fish/ includes swim/'
