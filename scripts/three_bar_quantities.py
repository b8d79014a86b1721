"""Quantities of the three-bar benchmark (doc/three_bar.md Sec. 1.6) computed from a history,
and the one way scripts run flexmbd; shared by benchmarks/*.py and the study (scripts/study.py).
"""
import json
import os
import subprocess

import numpy as np

from history import read_history

# The bars' material (doc/three_bar.md Sec. 1.4) and its wave speeds (m/s): shear c_s and
# dilatational c_d, for the front speeds of the short analysis.
YOUNG, POISSON, DENSITY = 70000.0, 0.29, 7.8e-9
SHEAR_WAVE_SPEED = np.sqrt(YOUNG / (2 * (1 + POISSON)) / DENSITY) / 1e3
DILATATIONAL_WAVE_SPEED = np.sqrt(YOUNG * (1 - POISSON) / ((1 + POISSON) * (1 - 2 * POISSON)) / DENSITY) / 1e3

# The short analysis' stations along P (name, s in mm from A), prm/three_bar_wave.prm.
WAVE_STATIONS = [('P_s050', 50), ('P2', 100), ('P_s150', 150), ('P1', 200), ('P_s250', 250),
                 ('P3', 300), ('P_s350', 350)]


def crank_angle(h):
    """The crank angle in degrees: chord AB from +x, from the B probe, unwrapped (90 at t = 0)."""
    return np.degrees(np.unwrap(np.arctan2(400 + h['B_uy'], h['B_ux'])))


def arrival_time(t, vm, fraction=0.01):
    """The first time the von Mises history exceeds `fraction` of its peak: the front's arrival."""
    return t[int(np.argmax(vm > fraction * vm.max()))]


def front_speed(stations_s, arrivals):
    """Front speed (m/s) from a line through the arrival times (s) at the stations (mm)."""
    return 1e-3 / np.polyfit(stations_s, arrivals, 1)[0]


def run_command(flexmbd, prm, out, sets=()):
    """The command line of `flexmbd run PRM` into OUT with the --set list."""
    cmd = [flexmbd, 'run', prm, '--set', f'Output directory={out}']
    for s in sets:
        cmd += ['--set', s]
    return cmd


def solver_environment():
    """flexmbd's environment for measurements: one BLAS thread (the assembly threads itself)."""
    return dict(os.environ, OPENBLAS_NUM_THREADS='1')


def run_flexmbd(flexmbd, prm, out, sets=()):
    """Run flexmbd; on failure stop with its output. Returns (history, run_info, screen output)."""
    p = subprocess.run(run_command(flexmbd, prm, out, sets), capture_output=True, text=True,
                       env=solver_environment())
    if p.returncode != 0:
        raise SystemExit(p.stdout[-2000:] + p.stderr)
    return read_run(out) + (p.stdout,)


def read_run(out):
    """(history columns, run_info) of a finished run's output folder."""
    with open(os.path.join(out, 'run_info.json')) as f:
        info = json.load(f)
    return read_history(os.path.join(out, 'history.csv')), info
