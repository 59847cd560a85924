#!/usr/bin/env bash
# ci/lint.sh: the project's RTL lint, the same one harness/sim/tests/rtl_conventions.rs runs.
#
# Every file under rtl/ is linted as its own top with `verilator --lint-only -Wall`,
# with the RTL folders as module libraries and include paths (rtl/core holds the
# generated fpe_rom.vh). Linting all files at once with no top would report several
# tops at once, and the include file would not be found.
set -euo pipefail
cd "$(dirname "$0")/.."
dirs=(rtl/common rtl/fp rtl/core rtl/tb)
args=()
for d in "${dirs[@]}"; do args+=(-y "$d" "-I$d"); done
status=0
for f in $(find rtl -name '*.v' -o -name '*.sv' | sort); do
    verilator --lint-only -Wall "${args[@]}" "$f" || { echo "lint: $f" >&2; status=1; }
done
exit $status
