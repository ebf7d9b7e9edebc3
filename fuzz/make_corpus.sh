#!/bin/sh
# Builds the fuzzing corpora in fuzz/corpus/ (not committed): the hand-made seeds in
# fuzz/seeds/, plus, when the shared mocap folder is there, short cuts of its files
# (each BVH's hierarchy and first three frames; the ASF whole), and small models that
# the choreo binary ($CHOREO_BIN, default ../target/debug/choreo) learns from a few of
# them at coarse settings. Run from fuzz/.
set -eu
mocap="${CHOREO_MOCAP:-../../shared/mocap}"
[ -d "$mocap" ] || mocap="/work/shared/mocap"
for target in bvh asf amc; do
    mkdir -p "corpus/$target"
    cp "seeds/$target"/* "corpus/$target/"
done
mkdir -p corpus/model
if [ -d "$mocap" ]; then
    n=0
    for file in $(find "$mocap" -name '*.bvh' | sort | awk 'NR % 12 == 1'); do
        n=$((n + 1))
        awk '/^MOTION/ { print; print "Frames: 3"; getline; getline; print; for (i = 0; i < 3; i++) { getline; print }; exit } { print }' \
            "$file" > "corpus/bvh/shared_$n.bvh"
    done
    find "$mocap" -name '*.asf' -exec cp {} corpus/asf/ \;
    choreo="${CHOREO_BIN:-../target/debug/choreo}"
    if [ -x "$choreo" ]; then
        data="$mocap/bandai-namco-1/data"
        for take in walk_normal_001 bow_happy_001; do
            for cell in 60 90; do
                "$choreo" corpus learn "$data/dataset-1_$take.bvh" --rate 2 --cell "$cell" \
                    -o "corpus/model/${take}_$cell.json" > /dev/null
            done
        done
    fi
fi
ls corpus/* | wc -l
