"""Newmark (average acceleration) and HHT-alpha (alpha = -0.05) are second-order accurate: on a
nonlinear problem (the cantilever under a smoothly applied tip load that bends it through a
large deflection), the error of the tip displacement at the output times against a run with a
64x smaller increment falls by 4x per halving of the increment. The observed order is printed
and asserted >= 1.8."""
import math
import numpy as np
from _harness import run, prm, check_below, finish

common = ['Loads=TIP', 'Amplitudes=UP', 'Load TIP/Amplitude=UP', 'Load TIP/Vector=0, -4, 0',
          'Amplitude UP/End time=0.01', 'Time integration/End time=0.02',
          'Output/Output interval=2e-3', 'Output/VTU interval=0', 'Mesh/Elements along=4',
          'Stations=', 'Probes=TIP',
          'Newton/Residual tolerance=1e-9', 'Newton/Correction tolerance=1e-9']
schemes = {'Newmark': ['Time integration/Scheme=Newmark'],
           'HHT': ['Time integration/Scheme=HHT', 'Time integration/HHT alpha=-0.05']}
steps = [2e-3, 1e-3, 5e-4, 2.5e-4]
for name, sets in schemes.items():
    ref = run(prm('cantilever_dynamic.prm'), f'order_{name}_ref',
              common + sets + [f'Time integration/Time step size={steps[-1] / 16}'])
    print(f'{name}: max |TIP_uy| = {np.abs(ref["TIP_uy"]).max():.2f} mm')
    errors = []
    for dt in steps:
        h = run(prm('cantilever_dynamic.prm'), f'order_{name}_{dt}',
                common + sets + [f'Time integration/Time step size={dt}'])
        e = max(np.abs(h['TIP_uy'] - ref['TIP_uy']).max(), np.abs(h['TIP_ux'] - ref['TIP_ux']).max())
        errors.append(e)
    orders = [math.log2(errors[i] / errors[i + 1]) for i in range(len(errors) - 1)]
    for dt, e in zip(steps, errors):
        print(f'  dt = {dt:.3g} s: error {e:.4g} mm')
    print(f'  observed orders: {", ".join(f"{p:.3f}" for p in orders)}')
    check_below(f'{name}: -(observed order on the two finest pairs)', -min(orders[-2:]), -1.8)
finish()
