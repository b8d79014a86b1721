"""Benchmark (not a test): the full 0.25 s three-bar with explicit central differences
(prm/three_bar_explicit.prm, default mesh 32 Q2 per bar, 5265 DoFs) against the implicit HHT
main job (prm/three_bar.prm, same mesh): energy balance, crank angle, peak von Mises at P1, Q1,
L1, midpoint deflections, the B and C displacement histories (largest difference over the
motion amplitude), increments, dt_crit, ns per DoF per step and wall time. Then dt_crit
against the joint penalty factor. Prints Markdown tables for doc/benchmarks.md.

usage: /usr/bin/python3 benchmarks/explicit_three_bar.py build/flexmbd [output_root] [gamma]
(with 'gamma': the dt_crit table only)"""
import re
import os
import sys

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, '..', 'scripts'))
from three_bar_quantities import crank_angle, run_flexmbd  # noqa: E402

flexmbd = sys.argv[1]
root = sys.argv[2] if len(sys.argv) > 2 else 'output/benchmarks'


def run(prm, out, sets=()):
    return run_flexmbd(flexmbd, os.path.join(here, '..', 'prm', prm), out, sets)


def compare(runs):
    (he, ie, log), (hi, ii, _) = runs['Central difference'], runs['HHT']
    print()
    print('| history | motion amplitude (mm) | max abs(explicit - HHT) (mm) | relative |')
    print('|---|---|---|---|')
    for p in ('B', 'C'):
        for c in ('ux', 'uy'):
            e, i = he[f'{p}_{c}'], hi[f'{p}_{c}']
            amplitude = i.max() - i.min()
            d = np.abs(e - i).max()
            print(f'| {p}_{c} | {amplitude:.1f} | {d:.3f} | {d / amplitude:.2e} |')
    print()
    print('  ' + [line for line in log.splitlines() if 'integrator' in line][0].strip())
    print(f'  dt_crit initial {ie["critical_increment_initial"]:.4g} s, smallest {ie["critical_increment_min"]:.4g} s, '
          f'{ie["stable_increment_refreshes"]:.0f} refreshes ({ie["refresh_seconds"]:.2f} s)')


only_gamma = len(sys.argv) > 3 and sys.argv[3] == 'gamma'
runs = {} if only_gamma else {'Central difference': run('three_bar_explicit.prm', os.path.join(root, 'explicit_full'),
                                  ['Output/VTU interval=0']),
        'HHT': run('three_bar.prm', os.path.join(root, 'hht_full'), ['Output/VTU interval=0'])}
print('| scheme | increments | mean dt (s) | max abs(E_total) / max W_ext | E_visc end (mJ) | crank 0.10 / 0.15 / 0.25 s (deg) '
      '| peak vM P1 / Q1 / L1 (MPa) | peak defl P1 / Q1 / L1 (mm) | ns per DoF per step | wall (s) |')
print('|---|---|---|---|---|---|---|---|---|---|')
for name, (h, info, _) in runs.items():
    t = h['time']
    crank = crank_angle(h)
    at = ' / '.join(f'{crank[int(np.argmin(abs(t - x)))]:.2f}' for x in (0.10, 0.15, 0.25))
    vm = ' / '.join(f'{h[s + "_vm"].max():.1f}' for s in ('P1', 'Q1', 'L1'))
    defl = ' / '.join(f'{h[s + "_defl"][np.argmax(abs(h[s + "_defl"]))]:.2f}' for s in ('P1', 'Q1', 'L1'))
    ns = info.get('ns_per_dof_per_step', float('nan'))
    print(f'| {name} | {info["increments"]} | {0.25 / info["increments"]:.3g} | '
          f'{np.abs(h["E_total"]).max() / h["W_ext"].max():.2e} | {h["E_visc"][-1]:.3g} | {at} | {vm} | {defl} | '
          f'{ns:.1f} | {info["wall_seconds"]:.1f} |', flush=True)
if not only_gamma:
    compare(runs)
print()
print()
print('| joint penalty factor | dt_crit (s) | element (s) | global (s) | couplings alone (s) | xi |')
print('|---|---|---|---|---|---|')
for gamma in (0.3, 1, 3, 10, 30, 100):  # noqa: E501
    _, _, out = run('three_bar_explicit.prm', os.path.join(root, f'explicit_gamma_{gamma}'),
                    ['Time integration/End time=1e-6', 'Output/VTU interval=0']
                    + [f'Joint {j}/Penalty factor={gamma}' for j in 'ABCD'])
    line = [x for x in out.splitlines() if 'integrator' in x][0]
    num = lambda key: re.search(key + r'(\d[0-9.e+-]*)', line).group(1)  # noqa: E731
    print(f'| {gamma} | {num("dt_crit = ")} | {num("element ")} | {num("global ")} | '
          f'{num("couplings alone ")} | {num("xi = ")} |', flush=True)
