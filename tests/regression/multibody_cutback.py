"""Cutback in the multibody HHT: the reduced three-bar (prm/three_bar_rom.prm on the coarse mesh)
with an increment of 2e-3 s (8 x the example's) and at most 3 Newton iterations per step. Steps
whose Newton iteration fails are halved and the steps walk back to the fixed grid; the run must
complete, report its cutbacks, keep its rows on the output grid (every 2e-3 s), and give the
crank angle at 0.10 / 0.15 / 0.25 s within 0.2 degrees of the same model integrated with the
example's 2.5e-4 s (no cutbacks)."""
import json
import math
import os
import numpy as np
from _harness import run, prm, check_below, finish

model = ['Mesh/Elements along=4', 'Time integration/Scheme=HHT', 'Output/Output interval=2e-3']
reference = run(prm('three_bar_rom.prm'), 'multibody_cutback_reference', model)
h = run(prm('three_bar_rom.prm'), 'multibody_cutback',
        model + ['Time integration/Time step size=2e-3', 'Multibody/Maximum iterations=3'])
info = json.load(open(os.path.join(os.getcwd(), 'regression_output', 'multibody_cutback',
                                   'run_info.json')))
check_below('cutbacks happened (a run without them tests nothing): -cutbacks', -info['cutbacks'], -1)
times = h['time']
check_below('rows on the output grid: max |t - k 2e-3|',
            np.abs(times - np.round(times / 2e-3) * 2e-3).max(), 1e-12)
check_below('end time reached: |t_end - 0.25|', abs(times[-1] - 0.25), 1e-12)


def crank(history):
    return np.unwrap(np.arctan2(400.0 + history['B_uy'], history['B_ux'])) * 180 / math.pi


for t in [0.10, 0.15, 0.25]:
    expected = np.interp(t, reference['time'], crank(reference))
    check_below(f'crank angle at {t} s: |angle - {expected:.4f} (dt = 2.5e-4 s)| (deg)',
                abs(np.interp(t, times, crank(h)) - expected), 0.2)
finish()
