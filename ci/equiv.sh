#!/usr/bin/env bash
# ci/equiv.sh: proves that a module of the working tree has the same logic
# as at a git revision, register for register: Yosys elaborates both (with
# SYNTHESIS defined, as synthesis reads them; submodules flattened in),
# pairs their signals by name (equiv_make), and proves every pair equal
# (equiv_simple, then equiv_induct, 3 cycles deep); it exits 1 when a pair
# is left unproven, which is what a changed register value gives. Made for
# edits that should change how the RTL reads to a simulator and not what
# it computes (docs/design-log.md, "Instructions per cycle").
#
# Usage: bash ci/equiv.sh REV MODULE [NAME=VALUE ...]
#   REV     a git revision (the RTL before the edit, e.g. HEAD)
#   MODULE  the module to compare (its file is found under rtl/)
#   NAME=VALUE  parameter overrides (chparam), for both sides
# Example: bash ci/equiv.sh HEAD fp32_div BITS_PER_STAGE=4 OPT_RADIX4=1
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { sed -n '2,16p' "$0" >&2; exit 2; }
rev=$1 mod=$2
shift 2
command -v yosys >/dev/null 2>&1 || { echo "ci/equiv.sh: needs yosys" >&2; exit 2; }
git rev-parse --verify -q "$rev^{commit}" >/dev/null || { echo "ci/equiv.sh: no revision '$rev'" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
git archive "$rev" rtl | tar -x -C "$tmp"

chp=""
for kv in "$@"; do
    [[ "$kv" == *=* ]] || { echo "ci/equiv.sh: '$kv' is not NAME=VALUE" >&2; exit 2; }
    chp+=" -set ${kv%%=*} ${kv#*=}"
done
[ -n "$chp" ] && chp="chparam$chp $mod;"

# one side: every RTL file of a tree (the libraries, as synthesis reads them)
side() {
    local root=$1 name=$2 files inc
    files=$(ls "$root"/rtl/common/*.v "$root"/rtl/fp/*.v "$root"/rtl/core/*.v | tr '\n' ' ')
    inc="-I$root/rtl/common -I$root/rtl/fp -I$root/rtl/core"
    echo "read_verilog -sv -DSYNTHESIS $inc $files; $chp hierarchy -top $mod; proc; flatten; memory; opt_clean; rename $mod $name; design -stash $name;"
}
script="$(side "$tmp" gold) $(side . gate)
design -copy-from gold -as gold gold; design -copy-from gate -as gate gate;
equiv_make gold gate equiv; hierarchy -top equiv; async2sync;
equiv_simple -seq 3; equiv_induct -seq 3; equiv_status -assert"
if yosys -q -l "$tmp/yosys.log" -p "$script" >/dev/null 2>&1; then
    echo "ci/equiv.sh: $mod${*:+ ($*)} has the same logic as at $rev"
else
    echo "ci/equiv.sh: $mod${*:+ ($*)} differs from $rev, or Yosys failed:" >&2
    grep -iE "unproven|error" "$tmp/yosys.log" > "$tmp/why" || true
    head -8 "$tmp/why" >&2
    exit 1
fi
