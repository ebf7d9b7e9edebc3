#!/usr/bin/env bash
# The outside check of docs/evaluation.md: the harness with every Bandai Namco dataset-1
# clip of the shared motion capture as the corpus, tested on recordings that are not in
# it: dataset-2 of the same public repository (other actors, other contents), the takes
# 001 and 002 of each of its 70 contents and styles (140 files, 393 windows).
#
#   scripts/outside-check.sh DATA_DIR [OPTION...]
#
# DATA_DIR: dataset/Bandai-Namco-Research-Motiondataset-2/data in a clone of
# https://github.com/BandaiNamcoResearchInc/Bandai-Namco-Research-Motiondataset (measured
# at its commit 74ead3b). Nothing is copied into this repository. OPTIONs go to
# `choreo eval inbetween` in place of the default
# `--methods interp,hermite,motion-graph --bootstrap 1000`.
#
# Environment: CHOREO_MOCAP (default ../shared/mocap beside the repository), CHOREO_BIN
# (default: build and use target/release/choreo).
set -euo pipefail

repo="$(cd "$(dirname "$0")/.." && pwd)"
if [ $# -lt 1 ] || [ "$1" = -h ] || [ "$1" = --help ]; then
  sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'
  [ $# -ge 1 ] && exit 0
  exit 2
fi
data="$1"
shift
tests=("$data"/dataset-2_*_00[12].bvh)
if [ ! -e "${tests[0]}" ]; then
  echo "outside-check.sh: no dataset-2_*_001.bvh or _002.bvh in $data" >&2
  exit 2
fi
mocap="${CHOREO_MOCAP:-$repo/../shared/mocap}"
corpus=("$mocap"/bandai-namco-1/data/*.bvh)
if [ ! -e "${corpus[0]}" ]; then
  echo "outside-check.sh: no Bandai Namco dataset-1 clips in $mocap/bandai-namco-1/data (set CHOREO_MOCAP)" >&2
  exit 2
fi
if [ -z "${CHOREO_BIN:-}" ]; then
  (cd "$repo" && cargo build --release --quiet --bin choreo)
  CHOREO_BIN="${CARGO_TARGET_DIR:-$repo/target}/release/choreo"
fi
if [ $# -eq 0 ]; then
  set -- --methods interp,hermite,motion-graph --bootstrap 1000
fi
exec "$CHOREO_BIN" eval inbetween --corpus "${corpus[@]}" --test "${tests[@]}" "$@"
