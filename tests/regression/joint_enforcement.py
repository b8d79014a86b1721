"""Penalty against Nitsche enforcement of the three-bar's joints at equal penalty factor
(gamma = 10, 8 Q2 per bar, first 0.05 s of the benchmark): Nitsche's translational violation
(gap) is at least 10x below the penalty's, the crank angle is the same to 0.01 deg, and the
penalty's gap follows 1/gamma (gamma 10 -> 100)."""
import numpy as np
from _harness import run, prm, check_below, finish


def three_bar(enforcement, gamma):
    sets = ['Mesh/Elements along=8', 'Time integration/End time=0.05', 'Output/VTU interval=0',
            'Stations=']
    sets += [f'Joint {j}/Enforcement={enforcement}' for j in 'ABCD']
    sets += [f'Joint {j}/Penalty factor={gamma}' for j in 'ABCD']
    h = run(prm('three_bar.prm'), f'joints_{enforcement}_{gamma}', sets)
    gap = max(h[j + '_gap'].max() for j in 'ABCD')
    tilt = max(h[j + '_tilt'].max() for j in 'ABCD')
    crank = np.degrees(np.arctan2(400 + h['B_uy'][-1], h['B_ux'][-1]))
    print(f'  {enforcement:8s} gamma = {gamma:4d}: max gap {gap:.3e} mm, max tilt {tilt:.3e}, '
          f'crank at 0.05 s {crank:.5f} deg')
    return gap, tilt, crank


pen10 = three_bar('Penalty', 10)
pen100 = three_bar('Penalty', 100)
nit10 = three_bar('Nitsche', 10)
check_below('Nitsche gap / penalty gap at gamma = 10', nit10[0] / pen10[0], 0.1)
check_below('|crank(Nitsche) - crank(penalty)| (deg)', abs(nit10[2] - pen10[2]), 0.01)
check_below('penalty gap(gamma = 100) / gap(gamma = 10) - 0.1 (1/gamma scaling)',
            abs(pen100[0] / pen10[0] - 0.1), 0.01)
finish()
