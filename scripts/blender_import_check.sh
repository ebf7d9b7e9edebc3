#!/usr/bin/env bash
# Imports each BVH into Blender headless and checks that Blender sees as many frames
# as the file's `Frames:` line and one bone per ROOT/JOINT. Needs the Debian package
# `blender`. Usage: scripts/blender_import_check.sh FILE.bvh...
set -euo pipefail
script="$(cd "$(dirname "$0")" && pwd)/blender_import_check.py"
if [ $# -eq 0 ]; then
  echo "usage: $0 FILE.bvh..." >&2
  exit 2
fi
for file in "$@"; do
  frames=$(grep -m1 -E '^[[:space:]]*Frames:' "$file" | tr -dc '0-9')
  bones=$(grep -c -E '^[[:space:]]*(ROOT|JOINT)[[:space:]]' "$file")
  blender -b --factory-startup --python-exit-code 1 --python "$script" -- \
    "$file" --frames "$frames" --bones "$bones" 2>&1 | grep -E 'BLENDER-CHECK|Error|error' || {
    echo "$file: Blender import check failed" >&2
    exit 1
  }
done
