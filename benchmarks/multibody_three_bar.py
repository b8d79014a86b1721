"""Benchmark (not a test): the reduced and the rigid three-bar against the full FE HHT three-bar
on the default mesh (32 Q2 per bar, 5265 DoFs), 0.25 s.
- FE: prm/three_bar.prm (HHT, dt = 2.5e-4).
- Reduced: prm/three_bar_rom.prm (Multibody HHT, same dt) for several numbers N of
  fixed-interface modes per body, and Multibody BDF for the .prm's N.
- Rigid: prm/three_bar_rigid.prm by BDF and by HHT.
Prints markdown tables: B, C and midpoint-deflection differences (max over time, relative to
each history's motion amplitude), peak von Mises at P1, Q1, L1 (and all stations), the
crank angles, the energy balance and the timings (reduction and integration separately).
Writes rom_vs_fe.png (B_ux, P1_defl, P1_vm and Q1_vm over time, and their differences).

usage: /usr/bin/python3 benchmarks/multibody_three_bar.py build/flexmbd [output_root] [--reuse-fe]"""
import os
import sys

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, '..', 'scripts'))
from three_bar_quantities import crank_angle as crank, read_run, run_flexmbd  # noqa: E402

flexmbd = sys.argv[1]
root = sys.argv[2] if len(sys.argv) > 2 and not sys.argv[2].startswith('--') else 'output/benchmarks'
reuse = '--reuse-fe' in sys.argv
prm_dir = os.path.join(here, '..', 'prm')


def run(name, prm, sets=()):
    out = os.path.join(root, 'mb_' + name)
    if not (reuse and name == 'fe' and os.path.exists(os.path.join(out, 'run_info.json'))):
        return run_flexmbd(flexmbd, os.path.join(prm_dir, prm), out, sets)[:2]
    return read_run(out)


fe, fe_info = run('fe', 'three_bar.prm')
t = fe['time']
rom = {}
for n in [0, 2, 4, 8]:
    sets = [f'Body {b}/Number of normal modes={n}' for b in 'PQL']
    rom[f'HHT N={n}'] = run(f'rom_hht_{n}', 'three_bar_rom.prm', sets)
rom['BDF N=4'] = run('rom_bdf_4', 'three_bar_rom.prm', ['Analysis=Multibody', 'Time integration/Scheme=BDF'])
rigid = {'BDF': run('rigid_bdf', 'three_bar_rigid.prm'),
         'HHT': run('rigid_hht', 'three_bar_rigid.prm', ['Analysis=Multibody', 'Time integration/Scheme=HHT'])}


def diffs(h):
    out = {}
    for c in ['B_ux', 'B_uy', 'C_ux', 'C_uy', 'P1_defl', 'Q1_defl', 'L1_defl']:
        y = np.interp(t, h['time'], h[c])
        out[c] = abs(y - fe[c]).max() / (fe[c].max() - fe[c].min())
    return out


print(f"FE: {fe_info['dofs']} DoFs, {fe_info['increments']} increments, {fe_info['wall_seconds']:.1f} s wall\n")
print('| model | B (x, y) | C (x, y) | P1 / Q1 / L1 deflection | peak vM P1 / Q1 / L1 (MPa) | integration (s) | reduction (s) |')
print('|---|---|---|---|---|---|---|')
print(f"| FE HHT | | | | {fe['P1_vm'].max():.2f} / {fe['Q1_vm'].max():.2f} / {fe['L1_vm'].max():.2f} | {fe_info['wall_seconds']:.1f} | |")
for name, (h, info) in rom.items():
    d = diffs(h)
    peaks = ' / '.join(f"{h[s].max():.2f} ({100 * (h[s].max() / fe[s].max() - 1):+.1f} %)" for s in ['P1_vm', 'Q1_vm', 'L1_vm'])
    print(f"| {name} ({info['velocities'] - 18} modes) | {100 * d['B_ux']:.3f} %, {100 * d['B_uy']:.3f} % | "
          f"{100 * d['C_ux']:.3f} %, {100 * d['C_uy']:.3f} % | "
          f"{100 * d['P1_defl']:.1f} / {100 * d['Q1_defl']:.1f} / {100 * d['L1_defl']:.1f} % | {peaks} | "
          f"{info['integration_seconds']:.3f} | {info['reduction_seconds']:.2f} |")
print('\nDifferences: max over time of |ROM - FE|, relative to the FE history\'s motion amplitude (max - min).')

print('\n| station | FE peak (MPa) | ' + ' | '.join(rom) + ' |')
print('|---|---|' + '---|' * len(rom))
for s in ['P1', 'P2', 'P3', 'Q1', 'Q2', 'Q3', 'L1', 'L2', 'L3']:
    c = s + '_vm'
    print(f'| {s} | {fe[c].max():.2f} | ' + ' | '.join(f"{h[c].max():.2f} ({100 * (h[c].max() / fe[c].max() - 1):+.1f} %)" for h, _ in rom.values()) + ' |')

print('\n| model | crank 0.10 / 0.15 / 0.25 s (deg) | E_kin after 0.15 s: spread / mean | max abs E_total / W_ext | integration (s) |')
print('|---|---|---|---|---|')
for name, (h, info) in list(rigid.items()) + [('FE HHT', (fe, fe_info))] + list(rom.items()):
    th = h['time']
    ang = ' / '.join(f'{np.interp(tt, th, crank(h)):.3f}' for tt in (0.10, 0.15, 0.25))
    late = th >= 0.15 - 1e-9
    ek = h['E_kin'][late]
    wall = info.get('integration_seconds', info['wall_seconds'])
    label = ('rigid ' + name) if name in rigid else name
    print(f"| {label} | {ang} | {(ek.max() - ek.min()) / ek.mean():.2e} | {abs(h['E_total']).max() / h['W_ext'].max():.2e} | {wall:.3f} |")

try:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    h = rom['HHT N=4'][0]
    fig, ax = plt.subplots(4, 1, figsize=(8, 10), sharex=True)
    for a, c, label in zip(ax, ['B_ux', 'P1_defl', 'P1_vm', 'Q1_vm'], ['B u_x (mm)', 'P1 deflection (mm)', 'P1 von Mises (MPa)', 'Q1 von Mises (MPa)']):
        a.plot(t, fe[c], 'k-', lw=1.2, label='full FE, HHT (5265 DoFs)')
        a.plot(h['time'], h[c], 'r--', lw=1.0, label='reduced (4 normal modes per bar), HHT')
        a.plot(t, np.interp(t, h['time'], h[c]) - fe[c], 'b-', lw=0.6, label='reduced - FE')
        a.set_ylabel(label)
        a.grid(alpha=0.3)
    ax[0].legend(fontsize=8)
    ax[-1].set_xlabel('time (s)')
    fig.tight_layout()
    fig.savefig(os.path.join(root, 'rom_vs_fe.png'), dpi=110)
    print('\nwrote ' + os.path.join(root, 'rom_vs_fe.png'))
except ImportError:
    pass
