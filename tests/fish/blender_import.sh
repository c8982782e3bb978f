#!/usr/bin/env bash
# ctest gltf.blender_import: export the default shot's swim cycle as glTF and
# import it with Blender's glTF importer. Skips (77) without Blender.
#   blender_import.sh FINRAY SOURCE_DIR
set -euo pipefail
finray="$1" source="$2"
command -v blender >/dev/null 2>&1 || { echo "blender is not installed: skipped"; exit 77; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$finray" export "$source/scenes/tuna_swim.json" --gltf "$tmp/tuna.glb" --keys 8
status=0
blender --background --factory-startup --python "$source/tests/fish/blender_import.py" -- "$tmp/tuna.glb" 8 \
  >"$tmp/log" 2>&1 || status=$?
grep -E "^blender_import:|Error" "$tmp/log" || tail -20 "$tmp/log"
exit "$status"
