#!/usr/bin/env bash
# The README's first command: set up, build, and run the main job.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh"
export OPENBLAS_NUM_THREADS=1
cd "$root"
main_job=prm/cantilever_dynamic.prm
./build/flexmbd run "$main_job"
/usr/bin/python3 scripts/plot_history.py output/cantilever_dynamic/history.csv
