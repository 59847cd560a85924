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
# it also builds the top with Verilator's --prof-cfuncs (each C++ function
# named after the file and line of a statement in it: IVISNAV_VERILATOR_FLAGS
# and IVISNAV_CXX_OPT, a cache key of its own) and prints the per-file
# ("module") and the 40 largest per-line counts of the back-to-back run.
# Those come from a build without inlining, so they are larger than the
# plain build's, and Verilator merges statements into functions, so a
# line's count is a lead, not a measurement: the plain count before and
# after a change decides. The counts include the harness's own work per
# cycle (the AXI master, its monitor, the driver): the bench's cost, as a
# campaign pays it. Needs valgrind (apt-get install valgrind); each count
# takes a few seconds to a minute.
set -euo pipefail
shopt -s inherit_errexit
export LC_ALL=C   # one collation for sort and join
cd "$(dirname "$0")/.."
command -v valgrind >/dev/null 2>&1 || { echo "ci/sim-profile.sh: needs valgrind (apt-get install valgrind)" >&2; exit 1; }
cargo build --release -p ivisnav-sim --example sim_cost >/dev/null 2>&1 \
    || cargo build --release -p ivisnav-sim --example sim_cost
bin="${CARGO_TARGET_DIR:-target}/release/examples/sim_cost"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
IDLE_A=10000 IDLE_B=60000   # idle cycles of the two idle counts

# instructions of one run of the example (the model is built first, outside
# the count); its own output is kept in $tmp/NAME.txt
count() {
    valgrind --tool=callgrind --error-exitcode=3 --callgrind-out-file="$tmp/$1.out" \
        "$bin" "$2" "$3" >"$tmp/$1.txt" 2>"$tmp/$1.log" \
        || { echo "ci/sim-profile.sh: $bin $2 $3 failed under valgrind:" >&2; cat "$tmp/$1.log" >&2; return 1; }
    grep "refs:" "$tmp/$1.log" | awk '{gsub(",", "", $NF); print $NF}'
}
# the simulated cycles of a counted back-to-back run ("b2b: R runs, C cycles, ...")
cycles() { awk '{print $4}' "$tmp/$1.txt"; }

plain() {
    "$bin" idle 10 >/dev/null  # builds the model if it is not cached
    local a b i j ca cb
    a=$(count b20 b2b 20); b=$(count b220 b2b 220)
    i=$(count i10 idle $IDLE_A); j=$(count i60 idle $IDLE_B)
    ca=$(cycles b20); cb=$(cycles b220)
    echo "back to back: $(( (b - a) / (cb - ca) )) instructions per cycle ($((cb - ca)) cycles)"
    echo "idle:         $(( (j - i) / (IDLE_B - IDLE_A) )) instructions per cycle"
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
            END { for (k in tot) print k, tot[k] }' | sort -k1,1 > "$tmp/$f.$mode"
    done
    read -r ca cb < "$tmp/cycles"
    join -a 2 -e 0 -o 0,1.2,2.2 "$tmp/b20.$mode" "$tmp/b220.$mode" \
        | awk -v c=$((cb - ca)) '{printf "%8.0f  %s\n", ($3 - $2) / c, $1}' | sort -rn
}

echo "== plain build (the default flags)"
plain
if [ "${1:-}" = "--modules" ]; then
    echo "== --prof-cfuncs build: per module, instructions per back-to-back cycle"
    # whatever happens, leave the plain build in the model cache
    trap 'rm -rf "$tmp"; env -u IVISNAV_VERILATOR_FLAGS -u IVISNAV_CXX_OPT "$bin" idle 10 >/dev/null 2>&1 || true' EXIT
    export IVISNAV_VERILATOR_FLAGS="--prof-cfuncs" IVISNAV_CXX_OPT="VM_PROFC=0"
    "$bin" idle 10 >/dev/null
    count b20 b2b 20 >/dev/null; count b220 b2b 220 >/dev/null
    per mod
    echo "== per line (module__lLINE), the 40 largest"
    per line > "$tmp/lines"
    head -40 "$tmp/lines"
fi
