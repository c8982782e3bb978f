#!/usr/bin/env bash
# ctest gltf.blender_import: export the default shot's swim cycle, and the
# photo fish's (scenes/photo/underwater.json: the barramundi built from its
# photograph, textured), as glTF and import each with Blender's glTF
# importer. Skips (77) without Blender.
#   blender_import.sh FINRAY SOURCE_DIR
set -euo pipefail
finray="$1" source="$2"
command -v blender >/dev/null 2>&1 || { echo "blender is not installed: skipped"; exit 77; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
status=0
for shot in tuna_swim photo/underwater; do
  glb="$tmp/$(basename "$shot").glb"
  "$finray" export "$source/scenes/$shot.json" --gltf "$glb" --keys 8
  blender --background --factory-startup --python "$source/tests/fish/blender_import.py" -- "$glb" 8 \
    >"$tmp/log" 2>&1 || status=$?
  grep -E "^blender_import:|Error" "$tmp/log" || tail -20 "$tmp/log"
done
exit "$status"
