"""Amplitude Type = Function in a real run: the cantilever's tip pulse (UP - DOWN, two smooth
steps) with UP and DOWN written as formulas of t, 10x^3 - 15x^4 + 6x^5 with x clamped to
[0, 1], gives the same history as the built-in Smooth step amplitudes (to round-off of the
amplitude values, 1e-9 of each column's range). Coarse mesh, 40 ms: the rise, hold and fall."""
import numpy as np
from _harness import run, prm, check_below, finish

short = ['Mesh/Elements along=4', 'Time integration/End time=0.04', 'Output/VTU interval=0']


def smooth_step(t0, t1):
    x = f'min(max((t - {t0})/({t1} - {t0}), 0), 1)'
    return f'10*{x}^3 - 15*{x}^4 + 6*{x}^5'


formulas = []
for name, (t0, t1) in {'UP': (0, 0.01), 'DOWN': (0.02, 0.03)}.items():
    formulas += [f'Amplitude {name}/Type=Function', f'Amplitude {name}/Expression=' + smooth_step(t0, t1)]

built_in = run(prm('cantilever_dynamic.prm'), 'function_amplitude_smooth_step', short)
formula = run(prm('cantilever_dynamic.prm'), 'function_amplitude_formula', short + formulas)
assert len(built_in['time']) == len(formula['time']) > 10
for column in ['TIP_uy', 'MID_uy', 'TIP_vy', 'ROOT_vm', 'E_total']:
    a, b = built_in[column], formula[column]
    check_below(f'{column}: max |formula - Smooth step| / range', np.abs(a - b).max() / np.ptp(a), 1e-9)
finish()
