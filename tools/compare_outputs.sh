#!/usr/bin/env bash
# Runs every shipped scenario (the experiments in their --quick form, the single
# runs, and `upright list --configs`) with two upright binaries and compares what
# they write, file by file; for a reorganisation that must not change any output.
#
#   tools/compare_outputs.sh OLD_BINARY NEW_BINARY [WORK_DIR]
#
# Exit status 0 if every output is byte-identical. trials.jsonl (the journal, in
# completion order, which depends on thread timing) is compared sorted by line, without
# the build fingerprint of its header (which differs by binary).
# About 6 minutes per binary on two cores.
set -euo pipefail
old=$1
new=$2
work=${3:-$(mktemp -d)}
cd "$(dirname "$0")/.."
status=0
for tag in old new; do
    bin=$old
    [ "$tag" = new ] && bin=$new
    mkdir -p "$work/$tag"
    "$bin" list --configs > "$work/$tag/list_configs.txt"
    for s in scenarios/*.ron; do
        name=$(basename "$s" .ron)
        out="$work/$tag/$name"
        rm -rf "$out"
        if grep -q "experiment:" "$s"; then
            "$bin" run "$s" --quick --threads 2 --out "$out" > "$work/$tag/$name.stdout" 2>&1
        elif grep -q "learn:" "$s"; then
            continue # a learning scenario: `upright learn`, checked by tests/shipped_model.rs
        else
            "$bin" run "$s" --out "$out" > "$work/$tag/$name.stdout" 2>&1
        fi
        # The journal's line order is the order trials finished in; its header names the
        # build.
        if [ -f "$out/trials.jsonl" ]; then
            sed -E '1s/,"build":"[^"]*"//' "$out/trials.jsonl" | sort > "$out/trials.jsonl.sorted" \
                && rm "$out/trials.jsonl"
        fi
        # The printed run time differs from run to run, the output directory by binary.
        sed -i -E -e 's/in [0-9.]+ s \([0-9.]+ trials\/s\)/in T s (R trials\/s)/' \
            -e "s|$work/$tag|OUT|g" "$work/$tag/$name.stdout"
    done
done
if diff -r "$work/old" "$work/new"; then
    echo "every output byte-identical ($work)"
else
    echo "outputs differ ($work)"
    status=1
fi
exit $status
