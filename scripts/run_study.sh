#!/usr/bin/env bash
# The comparison study in one command (doc/study.md): runs the study's matrix into
# output/study/runs/ (skipping runs that are up to date), then writes output/study/report.md,
# report.html, its figures and the ParaView frames of the stress wave.
#   scripts/run_study.sh [--quick] [--jobs N] [--set "Sub/Entry=value"]... [--output DIR]
# Needs build/flexmbd and the packages of scripts/setup.sh.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export OPENBLAS_NUM_THREADS=1
exec /usr/bin/python3 "$root/scripts/study.py" "$@"
