"""Cutback with fixed increments: prm/three_bar.prm with all three Young's moduli at 7e7 MPa
(1000 x the aluminium's: the rigid limit) on the default mesh (32 Q2 per bar) and the .prm's
fixed increment of 2.5e-4 s. Newton fails at a few increments of the fast free motion; each
failed increment is halved and the increments walk back to the fixed grid. The run must
complete, report its cutbacks, keep its history rows on the output times (every 1e-3 s), and
reproduce the crank angle of the rigid-body limit at 0.10 / 0.15 / 0.25 s (137.6046 / 199.4526 /
331.9503 degrees, the converged rigid-body answer of regression/multibody_rigid) within 0.2
degrees. About 2.5 minutes."""
import json
import math
import os
import numpy as np
from _harness import run, prm, check_below, finish

stiff = [f"Body {b}/Young's modulus=7e7" for b in 'PQL'] + ['Output/VTU interval=0']
h = run(prm('three_bar.prm'), 'cutback_rigid_limit', stiff)
info = json.load(open(os.path.join(os.getcwd(), 'regression_output', 'cutback_rigid_limit',
                                   'run_info.json')))
check_below('cutbacks happened (a run without them tests nothing): -cutbacks', -info['cutbacks'], -1)
times = h['time']
check_below('rows on the output grid: max |t - k 1e-3|',
            np.abs(times - np.round(times / 1e-3) * 1e-3).max(), 1e-12)
check_below('end time reached: |t_end - 0.25|', abs(times[-1] - 0.25), 1e-12)
crank = np.unwrap(np.arctan2(400.0 + h['B_uy'], h['B_ux'])) * 180 / math.pi
for t, expected in [(0.10, 137.6046), (0.15, 199.4526), (0.25, 331.9503)]:
    check_below(f'crank angle at {t} s: |angle - rigid {expected}| (deg)',
                abs(np.interp(t, times, crank) - expected), 0.2)
finish()
