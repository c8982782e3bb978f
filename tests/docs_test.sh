#!/usr/bin/env bash
# The test inventory (docs/tests.md) names every test file that
# tests/CMakeLists.txt builds or runs, and every fuzz target: a test file
# added without a line there fails here.
# Usage: tests/docs_test.sh SOURCE_DIR
set -euo pipefail
src=$1
missing=0
for f in $(grep -oE "[a-z0-9_]+/[a-z0-9_]+_test\.(cpp|sh)|[a-z0-9_]+_test\.sh|fish/blender_import\.sh" "$src/tests/CMakeLists.txt" | sort -u) \
         $(grep -oE "finray_fuzz\([a-z]+" "$src/tests/CMakeLists.txt" | sed 's/finray_fuzz(\(.*\)/fuzz\/\1_fuzz.cpp/'); do
  f=${f#tests/}
  if ! grep -qF "\`$f\`" "$src/docs/tests.md"; then
    echo "docs/tests.md does not name $f"
    missing=1
  fi
done
exit $missing
