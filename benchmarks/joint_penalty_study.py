"""Benchmark (not a test): joint violation and crank angle against the penalty factor gamma,
over four decades, for penalty and Nitsche enforcement, on the flexible three-bar (prm/three_bar.prm, 8 Q2 elements per bar,
HHT, dt = 2.5e-4, full 0.25 s). Prints a Markdown table: max gap and tilt over all joints and
the run, crank angle at 0.10/0.15/0.25 s, Newton iterations, wall time.

usage: /usr/bin/python3 benchmarks/joint_penalty_study.py build/flexmbd [output_root]"""
import json
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'scripts'))
from history import read_history  # noqa: E402

flexmbd = sys.argv[1]
root = sys.argv[2] if len(sys.argv) > 2 else 'output/benchmarks'
prm = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'prm', 'three_bar.prm')
print('| enforcement | penalty factor | max gap (mm) | max tilt (rad) | crank 0.10 s | crank 0.15 s | crank 0.25 s | '
      'max E_joint / max W_ext | Newton iterations | wall s |')
print('|---|---|---|---|---|---|---|---|---|---|')
only = sys.argv[3] if len(sys.argv) > 3 else None  # 'Penalty' or 'Nitsche': one half only
for enforcement, gamma in [(e, g) for e in ('Penalty', 'Nitsche') for g in (1, 10, 100, 1000, 10000)
                           if only in (None, e)]:
    out = os.path.join(root, f'joints_{enforcement}_{gamma}')
    sets = ['Mesh/Elements along=8', 'Output/VTU interval=0', 'Stations=']
    sets += [f'Joint {j}/Penalty factor={gamma}' for j in 'ABCD']
    sets += [f'Joint {j}/Enforcement={enforcement}' for j in 'ABCD']
    cmd = [flexmbd, 'run', prm, '--set', f'Output directory={out}']
    for s in sets:
        cmd += ['--set', s]
    p = subprocess.run(cmd, capture_output=True, text=True,
                       env=dict(os.environ, OPENBLAS_NUM_THREADS='1'))
    if p.returncode != 0:
        # Nitsche needs a large enough penalty to be stable; report where it is not.
        reason = p.stderr.strip().splitlines()[-1][:80] if p.stderr.strip() else 'failed'
        print(f'| {enforcement} | {gamma} | run failed: {reason} | | | | | | | |', flush=True)
        continue
    h = read_history(os.path.join(out, 'history.csv'))
    info = json.load(open(os.path.join(out, 'run_info.json')))
    t = h['time']
    crank = np.degrees(np.unwrap(np.arctan2(400 + h['B_uy'], h['B_ux'])))
    at = [crank[int(np.argmin(abs(t - x)))] for x in (0.10, 0.15, 0.25)]
    gap = max(h[j + '_gap'].max() for j in 'ABCD')
    tilt = max(h[j + '_tilt'].max() for j in 'ABCD')
    print(f'| {enforcement} | {gamma} | {gap:.3e} | {tilt:.3e} | {at[0]:.3f} | {at[1]:.3f} | {at[2]:.3f} | '
          f'{h["E_joint"].max() / h["W_ext"].max():.2e} | {info["newton_iterations"]} | '
          f'{info["wall_seconds"]:.1f} |', flush=True)
