#!/usr/bin/env bash
# ci/sim-profile.sh: what the simulator spends on the full top, counted in
# executed instructions (valgrind), not in wall-clock time: on a shared
# machine the same bench differs by up to a factor 2 between runs, while an
# instruction count repeats to a few parts in 10^4. Use it to compare two
# versions of the RTL (docs/architecture.md, "Simulation speed").
#
# Usage: bash ci/sim-profile.sh [--modules]
#
# Prints the instructions per simulated cycle of ivisnav_top back to back
# (Estimator::run_images on bench-top images: 220 runs minus 20, so that
# the set-up cancels) and idle (60000 cycles minus 10000). With --modules
# it also builds the top with Verilator's --prof-cfuncs (one C++ function
# per process, named after its module and line: IVISNAV_VERILATOR_FLAGS
# and IVISNAV_CXX_OPT, a cache key of its own) and prints the per-module
# and the 40 largest per-line counts of the back-to-back run. Those come
# from a build without inlining, so they are larger than the plain
# build's; compare them with each other. Needs valgrind (apt-get install
# valgrind); each count takes a few seconds to a minute.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v valgrind >/dev/null 2>&1 || { echo "ci/sim-profile.sh: needs valgrind (apt-get install valgrind)" >&2; exit 1; }
cargo build --release -p ivisnav-sim --example sim_cost >/dev/null 2>&1 \
    || cargo build --release -p ivisnav-sim --example sim_cost
bin=target/release/examples/sim_cost
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# instructions of one run of the example (the model is built first, outside the count)
count() {
    valgrind --tool=callgrind --callgrind-out-file="$tmp/$1.out" "$bin" "$2" "$3" >/dev/null 2>"$tmp/$1.log"
    grep "refs:" "$tmp/$1.log" | awk '{gsub(",", "", $NF); print $NF}'
}
# the simulated cycles of a back-to-back run
cycles() { "$bin" b2b "$1" | awk '{print $4}'; }

plain() {
    "$bin" idle 10 >/dev/null  # builds the model if it is not cached
    local a b i j ca cb
    a=$(count b20 b2b 20); b=$(count b220 b2b 220)
    i=$(count i10 idle 10000); j=$(count i60 idle 60000)
    ca=$(cycles 20); cb=$(cycles 220)
    echo "back to back: $(( (b - a) / (cb - ca) )) instructions per cycle ($((cb - ca)) cycles)"
    echo "idle:         $(( (j - i) / 50000 )) instructions per cycle"
    echo "$ca $cb" > "$tmp/cycles"
}

per() {  # per-module (mod) or per-line (line) counts: the 220-run minus the 20-run, per cycle
    local mode=$1 f
    for f in b20 b220; do
        callgrind_annotate --threshold=100 "$tmp/$f.out" 2>/dev/null | awk -v mode="$mode" '
            match($0, /PROF__[A-Za-z0-9_]+__l[0-9]+/) {
                n = $1; gsub(",", "", n)
                m = substr($0, RSTART + 6, RLENGTH - 6)
                if (mode == "mod") sub(/__l[0-9]+$/, "", m)
                tot[m] += n
            }
            END { for (k in tot) print k, tot[k] }' | sort > "$tmp/$f.$mode"
    done
    read -r ca cb < "$tmp/cycles"
    join -a 2 -e 0 -o 0,1.2,2.2 "$tmp/b20.$mode" "$tmp/b220.$mode" \
        | awk -v c=$((cb - ca)) '{printf "%8.0f  %s\n", ($3 - $2) / c, $1}' | sort -rn
}

echo "== plain build (the default flags)"
plain
if [ "${1:-}" = "--modules" ]; then
    echo "== --prof-cfuncs build: per module, instructions per back-to-back cycle"
    export IVISNAV_VERILATOR_FLAGS="--prof-cfuncs" IVISNAV_CXX_OPT="VM_PROFC=0"
    "$bin" idle 10 >/dev/null
    count b20 b2b 20 >/dev/null; count b220 b2b 220 >/dev/null
    per mod
    echo "== per line (module__lLINE), the 40 largest"
    per line | head -40
    unset IVISNAV_VERILATOR_FLAGS IVISNAV_CXX_OPT
    "$bin" idle 10 >/dev/null  # leave the plain build in the cache
fi
