#!/usr/bin/env bash
# Prints an ablation table of docs/evaluation.md: each row one run of the example
# `evaluate_motionmind` (`cargo run --release --example evaluate_motionmind`) on a split of
# docs/evaluation.md, as ratios to interp at n = 5 / 15 / 30 (L2P, NPSS) and motionmind's
# foot skate, with interp's foot skate in the header.
#
#   scripts/motionmind-ablation.sh cmu|bandai "LABEL:KEY=VALUE,KEY=VALUE" ...   (split at the last colon)
#
# (KEY=VALUE as the example takes them: residual, gain, decay, network, cell, rate,
# sweeps; none for the defaults.) scripts/reproduce-docs.sh runs it for the tables.
set -euo pipefail

repo="$(cd "$(dirname "$0")/.." && pwd)"
mocap="${MOCAP:-${CHOREO_MOCAP:-$repo/../shared/mocap}}"
case "${1:-}" in
  cmu)
    corpus="$(printf '%s,' "$mocap"/cmu-ballet/05_0[2-9].amc "$mocap"/cmu-ballet/05_10.amc)"
    test="$(printf '%s,' "$mocap"/cmu-ballet/05_1[1-4].amc)"
    ;;
  bandai)
    corpus="$(ls "$mocap"/bandai-namco-1/data/*.bvh | grep -v _normal_ | paste -sd, -)"
    test="$(ls "$mocap"/bandai-namco-1/data/*_normal_*.bvh | paste -sd, -)"
    ;;
  *)
    echo "usage: scripts/motionmind-ablation.sh cmu|bandai \"LABEL:KEY=VALUE,...\" ..." >&2
    exit 2
    ;;
esac
shift
corpus="${corpus%,}"
test="${test%,}"
# ABLATION_PROFILE=dev uses the test build instead (the tables hold no timings).
profile="${ABLATION_PROFILE:-release}"
(cd "$repo" && cargo build --profile "$profile" --quiet --example evaluate_motionmind)
folder="$profile"
[ "$profile" = dev ] && folder=debug
example="${CARGO_TARGET_DIR:-$repo/target}/$folder/examples/evaluate_motionmind"

rows=""
header=""
for row in "$@"; do
  label="${row%:*}"
  settings="${row##*:}"
  IFS=',' read -r -a keys <<<"$settings"
  report="$("$example" "$corpus" "$test" ${keys[@]+"${keys[@]}"} 2>/dev/null)"
  # The example's third method (motionmind, now named hermite). Results rows have 11 cells (foot skate the 6th), ratio rows 8 (L2P ours the 5th,
  # NPSS ours the 7th); awk's fields count the empty one before the first '|'.
  line="$(awk -F' *[|] *' -v label="$label" '
    function tweened(name) { return name != "zero" && name != "interp" && name !~ /^\(|^---|^method$|published/ }
    NF == 13 && tweened($2) { skate[$3] = $7 }
    NF == 13 && $2 == "interp" { interp[$3] = $7 }
    NF == 10 && tweened($2) { l2p[$3] = $6; npss[$3] = $8 }
    END {
      printf "%s\t| %s | %s / %s / %s | %s / %s / %s | %s / %s / %s |\n", \
        interp[5] " / " interp[15] " / " interp[30], label, l2p[5], l2p[15], l2p[30], \
        npss[5], npss[15], npss[30], skate[5], skate[15], skate[30]
    }' <<<"$report")"
  [ -z "$header" ] && header="${line%%	*}"
  rows+="${line#*	}"$'\n'
done
echo "| variant | L2P | NPSS | foot skate (interp $header) |"
echo "|---|---|---|---|"
printf '%s' "$rows"
