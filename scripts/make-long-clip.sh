#!/usr/bin/env bash
# Writes the long clip of docs/benchmarks.md ("Long clips"): a BVH of FRAMES frames on
# the 22-joint Bandai Namco skeleton, the hierarchy and frame time of
# dataset-1_dance-short_normal_001.bvh and its 1901 frames repeated in order.
#
#   scripts/make-long-clip.sh OUT.bvh [FRAMES]     (FRAMES: 1000000 by default)
#
# CHOREO_MOCAP: the shared motion capture (default ../shared/mocap beside the repository).
set -euo pipefail

if [ $# -lt 1 ] || [ $# -gt 2 ]; then
  echo "usage: scripts/make-long-clip.sh OUT.bvh [FRAMES]" >&2
  exit 2
fi
out="$1"
frames="${2:-1000000}"
if ! [[ "$frames" =~ ^[1-9][0-9]*$ ]]; then
  echo "make-long-clip.sh: FRAMES must be a whole number above 0, found '$frames'" >&2
  exit 2
fi
repo="$(cd "$(dirname "$0")/.." && pwd)"
source="${CHOREO_MOCAP:-$repo/../shared/mocap}/bandai-namco-1/data/dataset-1_dance-short_normal_001.bvh"
if [ ! -f "$source" ]; then
  echo "make-long-clip.sh: $source: not found (set CHOREO_MOCAP to the shared motion capture)" >&2
  exit 2
fi
# Written beside OUT and renamed into place, so OUT is never half written.
partial="$(dirname "$out")/.$(basename "$out").$$.tmp"
trap 'rm -f "$partial"' EXIT
awk -v frames="$frames" '
  !motion { print; if ($1 == "MOTION") motion = 1; next }
  /^Frames:/ { next }
  /^Frame Time:/ { print "Frames: " frames; print; timed = 1; next }
  timed && NF { frame[count++] = $0 }
  END {
    if (count == 0) { print "make-long-clip.sh: no frames in the source" > "/dev/stderr"; exit 1 }
    for (i = 0; i < frames; i++) print frame[i % count]
  }' "$source" >"$partial"
mv "$partial" "$out"
trap - EXIT
echo "wrote $out ($frames frames)"
