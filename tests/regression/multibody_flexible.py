"""Reduced (Craig–Bampton, floating-frame) bodies against the full FE model of the same mesh.
1. One flexible bar hinged to the ground and driven by the moment rise (prm/pendulum.prm, 8 Q2,
   HHT dt = 2.5e-4, 0.05 s; reduced: 4 normal modes, no modal damping): tip displacement and
   hinge angle within 0.5 % of their motion, kinetic energy within 0.2 %, the tip's elastic
   deflection (from the line of the hinge angle) within 2 % of its range with geometric
   stiffening (measured 0.9 %; the linear modes alone lag the FE bending oscillation as the bar
   spins up to 50 rad/s: 6 %, checked above 3 %).
   The reduced-model file written by the first run, read back by a second: the same history.
2. The three-bar (16 Q2 per bar, 0.25 s, HHT dt = 2.5e-4; reduced: prm/three_bar_rom.prm, 4
   normal modes per bar): B and C displacement histories within 3 % of their motion, peak von
   Mises at P1, Q1, L1 within 10 %; the midpoint chord deflections P1, Q1, L1 (RMS of the
   difference over the FE peak): with geometric stiffening each within 1 % (issue 14 asks 3 %;
   measured 0.10 / 0.10 / 0.13 %, the linear modes 4.7 / 3.4 / 5.6 %), and each below 0.9 x the
   linear modes' (HHT against HHT at the same step; BDF's integration error differs from HHT's
   by 1-3 % of these vibrations). The same with BDF (IDA). Energy balance |E_kin + E_int -
   W_ext| / W_ext of the BDF run below 1e-5 (the integrator's own balance): with the linear
   modes, with Adams' modal damping and its dissipation E_damp (about 1 % of W_ext), and with
   stiffening (measured 1.2e-6: the second-order kinematics of doc/theory.md Sec. 9.3 keep the
   equations conservative; the first-order forces -K_g(s) eta they replaced gave 1.7e-4)."""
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


linear = run(prm('pendulum.prm'), 'mb_pendulum_rom_linear', rom_sets + ['Reduction/Geometric stiffening=false'])
for h in (fe, rom, linear):
    th = h['HINGE_angle']
    h['defl'] = -np.sin(th) * (400 + h['TIP_ux']) + np.cos(th) * h['TIP_uy']
for c, bound in [('TIP_ux', 5e-3), ('TIP_uy', 5e-3), ('HINGE_angle', 5e-3), ('defl', 0.02)]:
    check_below(f'pendulum {c}: max |ROM - FE| / FE range', abs(rom[c] - fe[c]).max() / motion(fe, c), bound)
check_below('pendulum defl, linear modes (no stiffening): -max |ROM - FE| / FE range (lags, > 3 %)',
            -abs(linear['defl'] - fe['defl']).max() / motion(fe, 'defl'), -0.03)
check_below('pendulum E_kin at the end: |ROM / FE - 1|', abs(rom['E_kin'][-1] / fe['E_kin'][-1] - 1), 2e-3)
worst = max(abs(again[c] - rom[c]).max() / max(abs(rom[c]).max(), 1e-30) for c in ['TIP_ux', 'TIP_uy', 'E_kin', 'E_int'])
check_below('reduced-model file read back: max relative history difference', worst, 1e-12)

# 2. The three-bar, reduced against full FE on the same 16-element mesh.
coarse = ['Mesh/Elements along=16', 'Output/VTU interval=0']
fe = run(prm('three_bar.prm'), 'mb_three_bar_fe', coarse)


def rms_over_peak(h, c):
    return np.sqrt(np.mean((np.interp(fe['time'], h['time'], h[c]) - fe[c])**2)) / abs(fe[c]).max()


for scheme in ['Multibody HHT', 'Multibody BDF']:
    sets = coarse + ['Analysis=Multibody', 'Time integration/Scheme=' + scheme.split()[1]]
    rom = run(prm('three_bar_rom.prm'), 'mb_three_bar_' + scheme.split()[1], sets)
    linear = run(prm('three_bar_rom.prm'), 'mb_three_bar_linear_' + scheme.split()[1],
                 sets + ['Reduction/Geometric stiffening=false'])
    # The deflections against the FE HHT run with the same HHT step only: their 100-200 Hz
    # vibration carries HHT's period error (0.3 % a period at 35 steps), which BDF does not share.
    for c, bound in ([('P1_defl', 0.01), ('Q1_defl', 0.01), ('L1_defl', 0.01)] if scheme == 'Multibody HHT' else []):
        e, e_linear = rms_over_peak(rom, c), rms_over_peak(linear, c)
        check_below(f'{scheme}: {c} RMS |ROM - FE| / FE peak, stiffening (linear modes: {e_linear:.4f})', e, bound)
        check_below(f'{scheme}: {c} the same, stiffening / linear modes', e / e_linear, 0.9)
    for c in ['B_ux', 'B_uy', 'C_ux', 'C_uy']:
        d = abs(np.interp(fe['time'], rom['time'], rom[c]) - fe[c]).max()
        check_below(f'{scheme}: {c} max |ROM - FE| / FE motion', d / motion(fe, c), 0.03)
    for s in ['P1', 'Q1', 'L1']:
        check_below(f'{scheme}: peak von Mises {s}: |ROM / FE - 1| (ROM {rom[s + "_vm"].max():.2f}, FE {fe[s + "_vm"].max():.2f} MPa)',
                    abs(rom[s + '_vm'].max() / fe[s + '_vm'].max() - 1), 0.10)
    if scheme == 'Multibody BDF':
        check_below('BDF energy balance, linear modes: max |E_total| / max W_ext',
                    abs(linear['E_total']).max() / linear['W_ext'].max(), 1e-5)
        check_below('BDF energy balance, geometric stiffening: max |E_total| / max W_ext',
                    abs(rom['E_total']).max() / rom['W_ext'].max(), 1e-5)
damped = run(prm('three_bar_rom.prm'), 'mb_three_bar_damped',
             coarse + ['Analysis=Multibody', 'Time integration/Scheme=BDF', 'Reduction/Modal damping=Adams',
                       'Reduction/Geometric stiffening=false'])
check_below('Adams modal damping: -E_damp / W_ext (dissipation, expected about 1 %)',
            -damped['E_damp'][-1] / damped['W_ext'].max(), -1e-3)
check_below('Adams modal damping: energy balance with E_damp, max |E_total| / max W_ext',
            abs(damped['E_total']).max() / damped['W_ext'].max(), 1e-5)
finish()
