#!/usr/bin/env bash
# The physics-step study (examples/physics_step/README.md): runs the cross-check and
# falls.ron --quick at each integration setting, one after the other, with one binary.
#
#   examples/physics_step/study.sh BINARY OUT_DIR SETTING...
#
# A SETTING is DT_MS:SOLVER:PGS, e.g. 1:1:8 (today's default: 1 ms, one solver
# iteration, 8 PGS iterations) or 2:1:8. Each writes OUT_DIR/<setting>/{cross,quick}
# and appends "setting experiment wall_s" to OUT_DIR/wall.txt. Compare two settings
# with examples/physics_step/compare.py.
set -euo pipefail
bin=$1 out=$2
shift 2
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
mkdir -p "$out"
for setting in "$@"; do
    IFS=: read -r dt_ms solver pgs <<<"$setting"
    dt=$(python3 -c "print($dt_ms/1000)")
    dir="$out/$setting"
    mkdir -p "$dir"
    for exp in cross quick; do
        if [ "$exp" = cross ]; then src="$here/cross_check.ron"; flag=""; else src="$root/scenarios/falls.ron"; flag="--quick"; fi
        scen="$dir/$exp.ron"
        # physics_dt after the scenario's duration; the robot's solver settings in
        # its config.
        sed -e "s|^    duration: 20.0,|    duration: 20.0,\n    physics_dt: $dt,|" \
            -e "s|robot: (type: \"jupp\")|robot: (type: \"jupp\", config: (solver_iterations: $solver, pgs_iterations: $pgs))|" \
            "$src" >"$scen"
        grep -q "physics_dt: $dt" "$scen" || { echo "could not set physics_dt in $scen" >&2; exit 1; }
        start=$(date +%s.%N)
        "$bin" run "$scen" $flag --threads 2 --out "$dir/$exp" >"$dir/$exp.log"
        end=$(date +%s.%N)
        echo "$setting $exp $(python3 -c "print(round($end-$start,1))")" >>"$out/wall.txt"
    done
done
