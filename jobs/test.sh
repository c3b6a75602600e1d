#!/usr/bin/env bash
# The README's test command: install what is missing, configure, build, run ctest.
# Usage: bash jobs/test.sh [build-dir]   (default: build). Exit code is ctest's.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"

bash "$here/jobs/setup-debian.sh"

# Open MPI refuses root and more ranks than cores unless told; CI runs as root on 2 cores.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1

start=$(date +%s)
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release
configured=$(date +%s)
cmake --build "$build" -j"$(nproc)"
built=$(date +%s)
status=0
(cd "$build" && ctest --output-on-failure --timeout 600) || status=$?
tested=$(date +%s)
echo "test.sh: configure $((configured - start)) s, build $((built - configured)) s," \
     "tests $((tested - built)) s" >&2
exit $status
