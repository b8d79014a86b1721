#!/usr/bin/env bash
# The README's second command: set up, build everything (the executable and every test), and
# run the whole test suite.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh"
export OPENBLAS_NUM_THREADS=1
cd "$root/build"
ctest --output-on-failure -j "${FLEXMBD_JOBS:-$(nproc)}"
