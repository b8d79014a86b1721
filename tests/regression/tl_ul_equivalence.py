"""Total and Updated Lagrangian are two forms of the same equations: on a large-deflection
dynamic cantilever (tip deflection about a quarter of the length) the probe histories agree
to 1e-8 of the motion, and so do the energies."""
import numpy as np
from _harness import run, prm, check_below, finish

common = ['Loads=TIP', 'Load TIP/Vector=0, -8, 0', 'Time integration/End time=0.03',
          'Time integration/Time step size=1e-3', 'Output/Output interval=1e-3',
          'Output/VTU interval=0', 'Mesh/Elements along=8',
          'Newton/Residual tolerance=1e-12', 'Newton/Correction tolerance=1e-12']
tl = run(prm('cantilever_dynamic.prm'), 'tl_ul_TL', common + ['Discretization/Formulation=Total Lagrangian'])
ul = run(prm('cantilever_dynamic.prm'), 'tl_ul_UL', common + ['Discretization/Formulation=Updated Lagrangian'])
scale = max(np.abs(tl['TIP_ux']).max(), np.abs(tl['TIP_uy']).max())
print(f'largest tip displacement {np.abs(tl["TIP_uy"]).max():.2f} mm of a 400 mm bar')
check_below('tip deflection is large: max |TIP_uy| / L > 0.2 (so the test means something)',
            -np.abs(tl['TIP_uy']).max() / 400.0, -0.2)
for probe in ['TIP', 'MID']:
    for c in ['ux', 'uy', 'vx', 'vy']:
        col = f'{probe}_{c}'
        ref = np.abs(np.concatenate([tl[f'{probe}_{c[0]}x'], tl[f'{probe}_{c[0]}y']])).max()
        check_below(f'|{col}(TL) - {col}(UL)| / max', np.abs(tl[col] - ul[col]).max() / ref, 1e-8)
check_below('|E_int(TL) - E_int(UL)| / max E_int',
            np.abs(tl['E_int'] - ul['E_int']).max() / tl['E_int'].max(), 1e-8)
check_below('|ROOT_vm(TL) - ROOT_vm(UL)| / max', np.abs(tl['ROOT_vm'] - ul['ROOT_vm']).max() /
            tl['ROOT_vm'].max(), 1e-8)
finish()
