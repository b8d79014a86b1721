#!/usr/bin/env bash
# The README's first command: set up, build the executable (only: the tests are built by
# scripts/run_tests.sh, the second command), and run the main job.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh" flexmbd
export OPENBLAS_NUM_THREADS=1
cd "$root"
# The three-bar mechanism of doc/three_bar.md, full 0.25 s, default mesh.
./build/flexmbd run prm/three_bar.prm
/usr/bin/python3 scripts/plot_history.py output/three_bar/history.csv --probes B,C --stations P1,Q1,L1
# The same mechanism as a multibody model: reduced bars (floating frames) and rigid bars, a few
# seconds together (doc/three_bar.md compares them with the FE run).
./build/flexmbd run prm/three_bar_rom.prm
./build/flexmbd run prm/three_bar_rigid.prm
