#!/usr/bin/env bash
# ci/lint.sh: the project's RTL lint, the same one harness/sim/tests/rtl_conventions.rs runs.
#
# Every file under rtl/ is linted as its own top with `verilator --lint-only -Wall`,
# with the RTL folders as module libraries. No file includes another (the engine's
# generated ROM is the module rtl/core/fpe_rom.v), so linting all files at once
# differs only in finding several tops (MULTITOP), which is why each is named here.
# A file with an `ifdef FORMAL` section (its properties, harness/cli/tests/formal.rs)
# is linted a second time with FORMAL defined.
set -euo pipefail
cd "$(dirname "$0")/.."
dirs=(rtl/common rtl/fp rtl/core rtl/tb)
args=()
for d in "${dirs[@]}"; do args+=(-y "$d" "-I$d"); done
status=0
for f in $(find rtl -name '*.v' -o -name '*.sv' | sort); do
    verilator --lint-only -Wall "${args[@]}" "$f" || { echo "lint: $f" >&2; status=1; }
    # a file with formal properties is linted with them too
    if grep -q '^`ifdef FORMAL' "$f"; then
        verilator --lint-only -Wall -DFORMAL "${args[@]}" "$f" || { echo "lint -DFORMAL: $f" >&2; status=1; }
    fi
done
exit $status
