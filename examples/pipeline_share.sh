#!/usr/bin/env bash
# The detection pipeline's share of the physics, counted in instructions (callgrind),
# on 20 s of Jupp walking through the default pipeline (examples/pipeline_share.ron).
#
#   examples/pipeline_share.sh [upright binary]
#
# Builds the release binary unless one is given, runs it under valgrind's callgrind
# (about 4 minutes) and prints the instructions per control tick of the pipeline
# (`Pipeline::tick_with_truth`, inclusive), per 1 ms step of rapier
# (`PhysicsPipeline::step`, inclusive), and the pipeline's share of one physics step
# and of the whole run. Instruction counts do not drift with the machine as timings
# do. Needs valgrind (`apt install valgrind`).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-}
if [[ -z "$bin" ]]; then
    cargo build --release --quiet
    bin=target/release/upright
fi
command -v valgrind > /dev/null || { echo "pipeline_share.sh: valgrind not found (apt install valgrind)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" \
    "$bin" run examples/pipeline_share.ron --out "$work/out" > "$work/log" 2>&1 \
    || { cat "$work/log" >&2; exit 1; }
total=$(grep -E '^summary:|^totals:' "$work/cg.out" | head -1 | awk '{print $2}')
tree=$(callgrind_annotate --tree=caller --inclusive=yes --threshold=100 "$work/cg.out" 2>/dev/null)
# "<inclusive Ir> (...) < caller (<calls>x)" lines just above each function's "*" line.
count() { # $1: function pattern -> "inclusive calls"
    awk -v pat="$1" '
        /^ *[0-9,]+ .*  < / { n = $0; sub(/.*\(/, "", n); sub(/x\).*/, "", n); gsub(",", "", n); calls += n; next }
        /\*  / { if ($0 ~ pat) { ir = $1; gsub(",", "", ir); print ir, calls; exit } calls = 0; next }
        { calls = 0 }' <<< "$tree"
}
read -r pipe ticks <<< "$(count 'Pipeline::tick_with_truth \[')"
read -r rapier steps <<< "$(count 'PhysicsPipeline::step \[')"
if [[ -z "${ticks:-}" || -z "${steps:-}" || "$ticks" == 0 || "$steps" == 0 ]]; then
    echo "pipeline_share.sh: Pipeline::tick_with_truth or PhysicsPipeline::step not found in the profile (built without debug info?)" >&2
    exit 1
fi
awk -v p="$pipe" -v t="$ticks" -v r="$rapier" -v s="$steps" -v all="$total" 'BEGIN {
    printf "pipeline: %d instructions per control tick (%d ticks)\n", p / t, t
    printf "rapier:   %d instructions per physics step (%d steps)\n", r / s, s
    printf "share:    %.2f%% of one physics step, %.3f%% of the run (%.2f G instructions)\n",
        100 * (p / t) / (r / s), 100 * p / all, all / 1e9
}'
