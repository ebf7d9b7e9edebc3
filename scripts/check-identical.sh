#!/usr/bin/env bash
# Checks that two commits behave the same: builds `choreo` at each, runs the demo and
# every command of the README's tour (taken from the BASE commit's README, so that both
# binaries know them) into two folders, and compares the folders byte for byte.
#
#   scripts/check-identical.sh BASE [HEAD]      (HEAD defaults to the working tree's HEAD)
#
# Compared: every file written, each command's standard output (transcript.txt) and
# the run's standard error. Two things are taken out before comparing, and only these:
#   - wall times: the `ms/transition` column of `choreo eval inbetween`'s tables and the
#     `ms_per_transition`/`ms_median` fields of its JSON (they differ from run to run);
#   - in variation maps (JSON with "chosen"), the fields "version" and "sampling" where
#     BASE's map has no such field (the versioned map added them); where both have
#     them they are compared like every other field.
# On success it prints every row of `choreo eval inbetween`'s table (its numbers are
# in the comparison), and names any command of HEAD's tour that BASE's tour lacks
# (those are not run: BASE's binary may not know them).
# Real data: ../shared/mocap from the repository, or $CHOREO_MOCAP. Builds use
# $CARGO_TARGET_DIR (or target/) with the dev profile; KEEP=1 keeps the work folder;
# TOUR=FILE takes the tour from FILE (a README) instead of BASE's README. The tour's
# `choreo studio` line is left out: a server runs until stopped and writes nothing (its
# own tests in tests/studio check it). WORK=DIR reuses a folder that KEEP=1 kept: the
# binaries built there are not built again.
set -euo pipefail

if [[ $# -lt 1 || $# -gt 2 ]]; then
    echo "usage: $0 BASE [HEAD]" >&2
    exit 2
fi
repo=$(git rev-parse --show-toplevel)
base=$(git -C "$repo" rev-parse --verify "$1^{commit}")
head=$(git -C "$repo" rev-parse --verify "${2:-HEAD}^{commit}")
mocap=$(realpath "${CHOREO_MOCAP:-$repo/../shared/mocap}")
target=${CARGO_TARGET_DIR:-$repo/target}
if [[ -n "${WORK:-}" ]]; then
    work=$(realpath "$WORK")
    rm -rf "$work/a/out" "$work/b/out" "$work/shared"
else
    work=$(mktemp -d "${TMPDIR:-/tmp}/check-identical.XXXXXX")
fi
if [[ "${KEEP:-0}" != 1 && -z "${WORK:-}" ]]; then
    trap 'rm -rf "$work"' EXIT
fi
mkdir -p "$work/shared"
ln -s "$mocap" "$work/shared/mocap"

# The tour: the ```sh blocks after the README's "## A tour" heading (or the file $TOUR).
if [[ -n "${TOUR:-}" ]]; then
    cat "$TOUR"
else
    git -C "$repo" show "$base:README.md"
fi | awk '
    /^## / { in_tour = ($0 ~ /^## A tour/) }
    in_tour && /^```sh/ { in_block = 1; next }
    in_block && /^```/ { in_block = 0; next }
    in_tour && in_block && !/^choreo studio/ { print }
' >"$work/tour.sh"
if ! grep -q '^choreo ' "$work/tour.sh"; then
    echo "no tour found in $base's README.md" >&2
    exit 1
fi

build() { # side commit
    local side=$1 commit=$2
    if [[ -n "${WORK:-}" && -x "$work/choreo-$side" ]]; then
        echo "reusing $work/choreo-$side" >&2
        return
    fi
    mkdir -p "$work/$side"
    # -m: files dated now, so that cargo rebuilds what the other side built from older ones.
    git -C "$repo" archive "$commit" | tar -x -m -C "$work/$side"
    echo "building $side = $(git -C "$repo" log -1 --format='%h %s' "$commit")" >&2
    (cd "$work/$side" && CARGO_TARGET_DIR=$target cargo build --quiet --bin choreo)
    cp "$target/debug/choreo" "$work/choreo-$side"
}

run() { # side
    local side=$1
    local tree=$work/$side
    mkdir -p "$tree/out"
    # Each command's standard output goes to out/transcript.txt after its command line.
    cat >"$work/run-$side.sh" <<EOF
set -euo pipefail
choreo() {
    printf '\$ choreo %s\n' "\$*" >>out/transcript.txt
    "$work/choreo-$side" "\$@" >>out/transcript.txt
}
choreo demo --out out/demo
$(cat "$work/tour.sh")
EOF
    echo "running the demo and the tour with $side" >&2
    (cd "$tree" && bash "$work/run-$side.sh" 2>"$work/stderr-$side.txt") || {
        echo "$side failed; its errors:" >&2
        cat "$work/stderr-$side.txt" >&2
        exit 1
    }
}

normalise() { # folder base_folder
    python3 - "$1" "$2" <<'EOF'
import json, re, sys, pathlib
root = pathlib.Path(sys.argv[1])
base = pathlib.Path(sys.argv[2])
def read_json(path):
    try:
        value = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, ValueError):
        return None
    return value if isinstance(value, dict) else None
for path in root.rglob("*"):
    if path.suffix == ".json":
        value = read_json(path)
        if value is None:
            continue
        # Both sides' files go through the same writer (compact, keys in file order).
        if "chosen" in value:
            base_value = read_json(base / path.relative_to(root)) or {}
            for key in ("version", "sampling"):
                if key not in base_value:
                    value.pop(key, None)
            path.write_text(json.dumps(value, separators=(",", ":")) + "\n")
        if "results" in value:
            for result in value["results"]:
                for key in ("ms_per_transition", "ms_median"):
                    result.pop(key, None)
            path.write_text(json.dumps(value, indent=2) + "\n")
transcript = root / "transcript.txt"
lines = transcript.read_text().splitlines(keepends=True)
timed = False
for i, line in enumerate(lines):
    if line.startswith("| method | n |"):
        timed = line.rstrip().endswith("| ms/transition |")
    elif not line.startswith("|"):
        timed = False
    elif timed:
        lines[i] = re.sub(r"\| [0-9.]+ \|\s*$", "| (time) |\n", line)
transcript.write_text("".join(lines))
EOF
}

build a "$base"
build b "$head"
run a
run b
normalise "$work/b/out" "$work/a/out"
normalise "$work/a/out" "$work/a/out"

# The commands of HEAD's tour that BASE's lacks: not run, said so.
git -C "$repo" show "$head:README.md" | awk '
    /^## / { in_tour = ($0 ~ /^## A tour/) }
    in_tour && /^```sh/ { in_block = 1; next }
    in_block && /^```/ { in_block = 0; next }
    in_tour && in_block && !/^choreo studio/ { print }
' >"$work/tour-head.sh"
if [[ -z "${TOUR:-}" ]] && ! cmp -s "$work/tour.sh" "$work/tour-head.sh"; then
    echo "not compared: HEAD's tour differs from BASE's; lines only in HEAD's:"
    grep -vxF -f "$work/tour.sh" "$work/tour-head.sh" | grep -v '^#' | sed 's/^/    /' || true
fi

files=$(cd "$work/a/out" && find . -type f | wc -l)
status=0
diff -r "$work/a/out" "$work/b/out" >"$work/diff.txt" || status=1
diff "$work/stderr-a.txt" "$work/stderr-b.txt" >"$work/diff-stderr.txt" || status=1
if [[ $status == 0 ]]; then
    echo "identical: $files files, the transcript of $(grep -c '^choreo ' "$work/tour.sh") tour commands and the demo," \
        "and standard error ($(wc -l <"$work/stderr-b.txt") lines), $(git -C "$repo" log -1 --format=%h "$base") vs $(git -C "$repo" log -1 --format=%h "$head")"
    echo "choreo eval inbetween's table, equal on both sides (ms/transition taken out):"
    awk '/^\$ choreo eval inbetween/ { on = 1; next } on && /^\$ choreo / { on = 0 }
        on && /^\| method \| n \| L2Q \| L2P/ { table = 1 } table && !/^\|/ { on = 0; table = 0 }
        table { print }' "$work/b/out/transcript.txt"
else
    echo "DIFFERENT:" >&2
    diff -rq "$work/a/out" "$work/b/out" >&2 || true
    head -20 "$work/diff.txt" | cut -c1-300 >&2
    head -20 "$work/diff-stderr.txt" | cut -c1-300 >&2
    exit 1
fi
