"""Reduced (Craig–Bampton, floating-frame) bodies against the full FE model of the same mesh.
1. One flexible bar hinged to the ground and driven by the moment rise (prm/pendulum.prm, 8 Q2,
   HHT dt = 2.5e-4, 0.05 s; reduced: 4 normal modes, no modal damping): tip displacement and
   hinge angle within 0.5 % of their motion, kinetic energy within 0.2 %, the tip's elastic
   deflection (from the line of the hinge angle) within 6 % of its range. The reduced model's
   linear modes have no centrifugal (geometric) stiffening: as the bar spins up to 50 rad/s the
   reduced bending oscillation lags the FE one, which is most of that 6 %.
   The reduced-model file written by the first run, read back by a second: the same history.
2. The three-bar (16 Q2 per bar, 0.25 s, HHT dt = 2.5e-4; reduced: prm/three_bar_rom.prm, 4
   normal modes per bar): B and C displacement histories within 3 % of their motion, peak von
   Mises at P1, Q1, L1 within 10 %; the same with BDF (IDA), whose energy balance
   |E_kin + E_int - W_ext| / W_ext stays below 1e-5; and with Adams' modal damping (BDF), the
   balance with the damping's dissipation E_damp (about 1 % of W_ext) below 1e-5."""
import os
import numpy as np
from _harness import run, prm, check_below, finish

# 1. The driven flexible pendulum.
fe = run(prm('pendulum.prm'), 'mb_pendulum_fe')
rom_sets = ['Analysis=Multibody', 'Time integration/Scheme=HHT', 'Reduction/Modal damping=0']
rom = run(prm('pendulum.prm'), 'mb_pendulum_rom', rom_sets)
rom_file = os.path.join(os.getcwd(), 'regression_output', 'mb_pendulum_rom', 'BAR.rom.h5')
again = run(prm('pendulum.prm'), 'mb_pendulum_rom_file', rom_sets + ['Body BAR/Reduced model file=' + rom_file])


def motion(h, c):
    return h[c].max() - h[c].min()


for h in (fe, rom):
    th = h['HINGE_angle']
    h['defl'] = -np.sin(th) * (400 + h['TIP_ux']) + np.cos(th) * h['TIP_uy']
for c, bound in [('TIP_ux', 5e-3), ('TIP_uy', 5e-3), ('HINGE_angle', 5e-3), ('defl', 0.06)]:
    check_below(f'pendulum {c}: max |ROM - FE| / FE range', abs(rom[c] - fe[c]).max() / motion(fe, c), bound)
check_below('pendulum E_kin at the end: |ROM / FE - 1|', abs(rom['E_kin'][-1] / fe['E_kin'][-1] - 1), 2e-3)
worst = max(abs(again[c] - rom[c]).max() / max(abs(rom[c]).max(), 1e-30) for c in ['TIP_ux', 'TIP_uy', 'E_kin', 'E_int'])
check_below('reduced-model file read back: max relative history difference', worst, 1e-12)

# 2. The three-bar, reduced against full FE on the same 16-element mesh.
coarse = ['Mesh/Elements along=16', 'Output/VTU interval=0']
fe = run(prm('three_bar.prm'), 'mb_three_bar_fe', coarse)
for scheme in ['Multibody HHT', 'Multibody BDF']:
    rom = run(prm('three_bar_rom.prm'), 'mb_three_bar_' + scheme.split()[1], coarse + ['Analysis=Multibody', 'Time integration/Scheme=' + scheme.split()[1]])
    for c in ['B_ux', 'B_uy', 'C_ux', 'C_uy']:
        d = abs(np.interp(fe['time'], rom['time'], rom[c]) - fe[c]).max()
        check_below(f'{scheme}: {c} max |ROM - FE| / FE motion', d / motion(fe, c), 0.03)
    for s in ['P1', 'Q1', 'L1']:
        check_below(f'{scheme}: peak von Mises {s}: |ROM / FE - 1| (ROM {rom[s + "_vm"].max():.2f}, FE {fe[s + "_vm"].max():.2f} MPa)',
                    abs(rom[s + '_vm'].max() / fe[s + '_vm'].max() - 1), 0.10)
    if scheme == 'Multibody BDF':
        check_below('BDF energy balance max |E_total| / max W_ext', abs(rom['E_total']).max() / rom['W_ext'].max(), 1e-5)
damped = run(prm('three_bar_rom.prm'), 'mb_three_bar_damped',
             coarse + ['Analysis=Multibody', 'Time integration/Scheme=BDF', 'Reduction/Modal damping=Adams'])
check_below('Adams modal damping: -E_damp / W_ext (dissipation, expected about 1 %)',
            -damped['E_damp'][-1] / damped['W_ext'].max(), -1e-3)
check_below('Adams modal damping: energy balance with E_damp, max |E_total| / max W_ext',
            abs(damped['E_total']).max() / damped['W_ext'].max(), 1e-5)
finish()
