"""Benchmark (not a test): the three-bar refinement family, like the thesis' Table 9 —
16, 32, 64, 128 elements along each bar, Q1 and Q2 (#1-1 ... #4-2), HHT, the full 0.25 s.
Tabulates DoFs, increments, Newton iterations, factorizations, wall time, crank angle at
0.25 s, peak von Mises at P1, Q1, L1 and peak midpoint deflections (Markdown).

usage: /usr/bin/python3 benchmarks/three_bar_refinement.py build/flexmbd [output_root] [sizes]"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'scripts'))
from three_bar_quantities import crank_angle, run_flexmbd  # noqa: E402

flexmbd = sys.argv[1]
root = sys.argv[2] if len(sys.argv) > 2 else 'output/benchmarks'
sizes = [int(x) for x in sys.argv[3].split(',')] if len(sys.argv) > 3 else [16, 32, 64, 128]
prm = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'prm', 'three_bar.prm')
print('| mesh | elements along x degree | DoFs | increments | Newton it. | factorizations | wall s | '
      'crank 0.25 s (deg) | max vM P1 / Q1 / L1 (MPa) | max defl P1 / Q1 / L1 (mm) |')
print('|---|---|---|---|---|---|---|---|---|---|')
for k, n in enumerate(sizes):
    for degree in (1, 2):
        out = os.path.join(root, f'three_bar_{n}_Q{degree}')
        h, info, _ = run_flexmbd(flexmbd, prm, out, [f'Mesh/Elements along={n}',
                                                     f'Discretization/Polynomial degree={degree}',
                                                     'Output/VTU interval=0'])
        crank = crank_angle(h)
        vm = ' / '.join(f'{h[s + "_vm"].max():.1f}' for s in ('P1', 'Q1', 'L1'))
        defl = ' / '.join(f'{np.abs(h[s + "_defl"]).max():.2f}' for s in ('P1', 'Q1', 'L1'))
        print(f'| #{k + 1}-{degree} | {n} x Q{degree} | {info["dofs"]} | {info["increments"]} | '
              f'{info["newton_iterations"]} | {info["factorizations"]} | {info["wall_seconds"]:.1f} | '
              f'{crank[-1]:.2f} | {vm} | {defl} |', flush=True)
