#!/usr/bin/env bash
# No source file over 600 lines and no function over 80 hold on the source
# tree, and the check catches a breach of each in a copy of it.
set -euo pipefail
source "$(dirname "$0")/check_breach.sh" check_sizes "$1"
long_function="int grown() {"$'\n'"$(for i in $(seq 90); do echo "  int v$i = $i;"; done)"$'\n'"  return 0;"$'\n'"}"
breach core/mesh.cpp "$long_function" 'core/mesh.cpp:[0-9]*: grown is 93 lines'
breach core/mesh.cpp "$(for i in $(seq 700); do echo "// line $i"; done)" 'core/mesh.cpp: [0-9]* lines (at most 600'
