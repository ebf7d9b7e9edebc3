#!/usr/bin/env bash
# Regenerates the measured tables of docs/*.md and the figures of docs/gallery.md from
# the shared motion capture, or checks that the committed ones are what the code gives.
#
#   scripts/reproduce-docs.sh           rewrite every table and figure in place
#   scripts/reproduce-docs.sh --check   change nothing; exit 1 naming every table or
#                                       figure whose deterministic content differs
#   --fast                              only the tables not marked slow, no figures
#                                       (what `cargo test --test cli docs` checks)
#   --gallery                           only the figures
#
# Environment: CHOREO_MOCAP (default ../shared/mocap beside the repository), CHOREO_BIN
# (default: build and use target/release/choreo).
#
# A table is a block of a docs/*.md file between two comment lines (invisible when the
# Markdown is rendered):
#
#   <!-- reproduce: choreo eval inbetween --corpus $MOCAP/cmu-ballet/05_02.amc ... -->
#   ... the command's standard output, exactly ...
#   <!-- /reproduce -->
#
# Adding a table is adding its first comment line where the table belongs, with the
# command (`choreo` is the built binary, `$MOCAP` the shared folder, bash syntax), and
# running this script, which fills in the output and the closing line. `reproduce slow:`
# instead of `reproduce:` keeps a table that takes more than a few seconds out of the
# test's fast check (the full `--check` still compares it).
#
# Timing cells: the columns whose header is one of TIMING_COLUMNS below. They are
# rewritten but never compared, so after a run `git diff docs/` shows changes in those
# cells only (and in nothing else if the code has not changed what it measures).
TIMING_COLUMNS=("ms/transition")
#
# A block's command may also draw figures: it writes them into "$FIGURES" (a scratch
# folder; in its output the folder's path reads `$FIGURES`), and each one is then compared
# with, or copied over, docs/figures/ of the same name (byte for byte).
#
# Gallery figures: every `choreo ...` line of a ``` block of docs/gallery.md is run in order in
# a scratch folder where `corpus/` is the repository's and `docs/gallery/` is fresh, with
# `$M` the CMU ballet BVH folder; each written docs/gallery/ file is then compared with,
# or copied over, the committed one (byte for byte: the figures are deterministic).
set -euo pipefail

repo="$(cd "$(dirname "$0")/.." && pwd)"
check=false
fast=false
gallery_only=false
for arg in "$@"; do
  case "$arg" in
    --check) check=true ;;
    --fast) fast=true ;;
    --gallery) gallery_only=true ;;
    -h | --help)
      sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'
      exit 0
      ;;
    *)
      echo "reproduce-docs.sh: unknown argument '$arg' (see --help)" >&2
      exit 2
      ;;
  esac
done

MOCAP="${CHOREO_MOCAP:-$repo/../shared/mocap}"
for set in bandai-namco-1 cmu-ballet cmu-ballet-bvh; do
  if [ ! -d "$MOCAP/$set" ]; then
    echo "reproduce-docs.sh: the shared motion capture's $set/ is not in $MOCAP (set CHOREO_MOCAP)" >&2
    exit 2
  fi
done
MOCAP="$(cd "$MOCAP" && pwd)"
export MOCAP CHOREO_MOCAP="$MOCAP"

if [ -z "${CHOREO_BIN:-}" ]; then
  (cd "$repo" && cargo build --release --quiet --bin choreo)
  CHOREO_BIN="${CARGO_TARGET_DIR:-$repo/target}/release/choreo"
fi
CHOREO_BIN="$(cd "$(dirname "$CHOREO_BIN")" && pwd)/$(basename "$CHOREO_BIN")"
export CHOREO_BIN

scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
failed=0
export FIGURES="$scratch/figures"
drawn_figures=()

# The table rows of a block with the timing columns' cells replaced by "(timing)".
mask_timings() {
  awk -v timing="$(printf '%s\n' "${TIMING_COLUMNS[@]}")" '
    BEGIN { n = split(timing, names, "\n"); for (i = 1; i <= n; i++) is_timing[names[i]] = 1 }
    /^\|/ {
      cells = split($0, cell, "|")
      row = in_table ? row + 1 : 0
      if (!in_table) {
        in_table = 1
        delete masked
        for (i = 1; i <= cells; i++) {
          name = cell[i]; gsub(/^ +| +$/, "", name)
          if (name in is_timing) masked[i] = 1
        }
      }
      line = ""
      for (i = 1; i <= cells; i++) {
        value = (i in masked && row > 0 && cell[i] !~ /^-+$/) ? " (timing) " : cell[i]
        line = line value (i < cells ? "|" : "")
      }
      print line
      next
    }
    { in_table = 0; print }
  '
}

# Runs one block's command from the repository's root, `choreo` being the binary and
# "$FIGURES" an empty scratch folder for the figures it draws.
run_block() {
  rm -rf "$FIGURES" && mkdir -p "$FIGURES"
  (cd "$repo" && bash -c 'set -euo pipefail; choreo() { "$CHOREO_BIN" "$@"; }; '"$1") |
    sed "s#$FIGURES#\$FIGURES#g"
}

# Compares (or copies) the figures the last block drew with docs/figures/.
take_figures() {
  local figure name
  for figure in "$FIGURES"/*; do
    [ -e "$figure" ] || continue
    name="docs/figures/$(basename "$figure")"
    drawn_figures+=("$name")
    if $check; then
      if ! cmp -s "$figure" "$repo/$name"; then
        echo "reproduce-docs.sh: $name differs from what its block's command draws" >&2
        failed=1
      fi
    else
      mkdir -p "$repo/docs/figures"
      cp "$figure" "$repo/$name"
    fi
  done
}

# Rewrites (or checks) the reproduce blocks of one Markdown file.
reproduce_file() {
  local file="$1" name="${1#"$repo"/}" out="$scratch/new.md" i j end slow command
  local -a lines
  local marker='^<!-- reproduce( slow)?: (.*) -->$'
  mapfile -t lines <"$file"
  : >"$out"
  i=0
  while [ "$i" -lt "${#lines[@]}" ]; do
    printf '%s\n' "${lines[i]}" >>"$out"
    if ! [[ "${lines[i]}" =~ $marker ]]; then
      i=$((i + 1))
      continue
    fi
    slow="${BASH_REMATCH[1]}"
    command="${BASH_REMATCH[2]}"
    # The committed output: up to the closing line (none yet: an empty block).
    end=$i
    for ((j = i + 1; j < ${#lines[@]}; j++)); do
      if [ "${lines[j]}" = "<!-- /reproduce -->" ]; then
        end=$j
        break
      fi
      [[ "${lines[j]}" == "<!-- reproduce"* ]] && break
    done
    if [ "$end" -gt $((i + 1)) ]; then
      printf '%s\n' "${lines[@]:i+1:end-i-1}" >"$scratch/old"
    else
      : >"$scratch/old"
    fi
    if $fast && [ -n "$slow" ]; then
      cp "$scratch/old" "$scratch/table"
    else
      echo "reproduce-docs.sh: $name: $command" >&2
      if run_block "$command" >"$scratch/table"; then
        take_figures
        if $check && ! diff -u --label "$name (committed)" --label "$name (reproduced)" \
          <(mask_timings <"$scratch/old") <(mask_timings <"$scratch/table") >&2; then
          echo "reproduce-docs.sh: $name: the table of '$command' is not what the command gives (diff above, timing cells masked)" >&2
          failed=1
        fi
      else
        echo "reproduce-docs.sh: $name: the command failed: $command" >&2
        cp "$scratch/old" "$scratch/table"
        failed=1
      fi
    fi
    cat "$scratch/table" >>"$out"
    printf '%s\n' "<!-- /reproduce -->" >>"$out"
    i=$((end + 1))
  done
  if ! $check; then
    cp "$out" "$file"
  fi
}

for file in "$repo"/docs/*.md; do
  if ! $gallery_only && grep -q '^<!-- reproduce' "$file"; then
    reproduce_file "$file"
  fi
done

# Every committed docs/figures/ file is drawn by some block (a full run only: --fast
# skips the slow blocks).
if ! $fast && ! $gallery_only; then
  for committed in "$repo"/docs/figures/*; do
    [ -e "$committed" ] || continue
    name="docs/figures/$(basename "$committed")"
    if ! printf '%s\n' "${drawn_figures[@]}" | grep -qxF "$name"; then
      echo "reproduce-docs.sh: $name: no reproduce block's command draws it" >&2
      failed=1
    fi
  done
fi

# The gallery's figures, from the commands shown beside them.
if ! $fast; then
  work="$scratch/gallery"
  figures=0
  mkdir -p "$work/docs/gallery"
  ln -s "$repo/corpus" "$work/corpus"
  commands="$(awk '/^```/ { inside = !inside; next } inside && /^choreo / { print }' "$repo/docs/gallery.md")"
  while IFS= read -r command; do
    echo "reproduce-docs.sh: docs/gallery.md: $command" >&2
    if ! (cd "$work" && M="$MOCAP/cmu-ballet-bvh" bash -c 'set -euo pipefail; choreo() { "$CHOREO_BIN" "$@"; }; '"$command" >/dev/null); then
      echo "reproduce-docs.sh: docs/gallery.md: the command failed: $command" >&2
      failed=1
    fi
  done <<<"$commands"
  for committed in "$repo"/docs/gallery/*; do
    if [ ! -e "$work/docs/gallery/$(basename "$committed")" ]; then
      echo "reproduce-docs.sh: docs/gallery/$(basename "$committed"): no command of docs/gallery.md draws it" >&2
      failed=1
    fi
  done
  for figure in "$work"/docs/gallery/*; do
    name="docs/gallery/$(basename "$figure")"
    if $check; then
      if ! cmp -s "$figure" "$repo/$name"; then
        echo "reproduce-docs.sh: $name differs from what its command in docs/gallery.md draws" >&2
        failed=1
      fi
    else
      cp "$figure" "$repo/$name"
    fi
    figures=$((figures + 1))
  done
  echo "reproduce-docs.sh: docs/gallery.md: $figures figures drawn" >&2
fi

if [ "$failed" -ne 0 ]; then
  exit 1
fi
if $check; then
  echo "reproduce-docs.sh: the committed tables$($fast || echo ' and figures') are what the code gives" >&2
fi
