#!/usr/bin/env bash
# A small dataset of the tank shot, checked by real consumers of one
# (scripts/dataset-check: the COCO schema, torchvision, OpenCV's optical
# flow, the EXR's layers). Skipped (77) where they are not installed.
# Usage: tests/dataset/consumers_test.sh SOURCE_DIR FINRAY WORK_DIR
set -euo pipefail
src=$1 finray=$2 work=$3
for need in oiiotool /usr/bin/python3; do
  command -v "$need" > /dev/null || { echo "skipped: $need is not installed (scripts/install-deps)"; exit 77; }
done
if ! /usr/bin/python3 -c "import cv2, torchvision, jsonschema" 2> /dev/null; then
  echo "skipped: python3-opencv, python3-torchvision or python3-jsonschema is not installed (scripts/install-deps)"
  exit 77
fi
rm -rf "$work"
"$finray" dataset "$src/scenes/datasets/tank.json" --out "$work" --frames 0-2 --size 320x240 --spp 4 --quiet
/usr/bin/python3 "$src/scripts/dataset-check" "$work" --flow-epe 1.0
