"""Penalty against Nitsche enforcement of the three-bar's joints at equal penalty factor
(gamma = 10, 8 Q2 per bar, first 0.05 s of the benchmark): Nitsche's translational violation
(gap) is at least 10x below the penalty's, the crank angle is the same to 0.01 deg, and the
penalty's gap follows 1/gamma (gamma 10 -> 100). The planar mechanism never tilts its hinges
(tilt at round-off for both), so the rotational part is checked on the hinged bar of
prm/pendulum.prm with an out-of-plane tip load of 50 N (the hinge must then carry a moment
about an in-plane axis): at gamma = 10 Nitsche's tilt and gap are at least 10x below the
penalty's, and its tip deflection is the same at gamma = 10 and 100 to 0.1 %, which the
penalty's reaches only as gamma grows."""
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
check_below('three-bar: hinge tilt, both enforcements (rad; planar: round-off)', max(pen10[1], nit10[1]), 1e-10)


def side_loaded(enforcement, gamma):
    h = run(prm('pendulum.prm'), f'joints_side_{enforcement}_{gamma}',
            ['Loads=DRIVE, SIDE', 'Load SIDE/Type=Traction', 'Load SIDE/Face=BAR_RIGHT',
             'Load SIDE/Vector=0, 0, 0.5', 'Load SIDE/Amplitude=UP',
             f'Joint HINGE/Enforcement={enforcement}', f'Joint HINGE/Penalty factor={gamma}'])
    r = h['HINGE_gap'].max(), h['HINGE_tilt'].max(), h['TIP_uz'][-1]
    print(f'  side load, {enforcement:8s} gamma = {gamma:4d}: max gap {r[0]:.3e} mm, max tilt {r[1]:.3e} rad, '
          f'tip u_z {r[2]:.4f} mm')
    return r


sp10, sn10, sn100 = side_loaded('Penalty', 10), side_loaded('Nitsche', 10), side_loaded('Nitsche', 100)
check_below('side load: Nitsche tilt / penalty tilt at gamma = 10', sn10[1] / sp10[1], 0.1)
check_below('side load: Nitsche gap / penalty gap at gamma = 10', sn10[0] / sp10[0], 0.1)
check_below('side load: Nitsche tip u_z, |gamma 10 / gamma 100 - 1|', abs(sn10[2] / sn100[2] - 1), 1e-3)
check_below('side load: penalty tip u_z at gamma = 10 is softer-hinged: |u_p / u_N - 1| > 1 % (-value)',
            -abs(sp10[2] / sn100[2] - 1), -0.01)
finish()
