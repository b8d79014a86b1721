"""Every linear solver and Newton variant reaches the same answer on the three-bar, and the AMG
preconditioner's iteration count stays bounded across the section refinement:
- the three-bar's first 0.01 s (40 increments, the drive ramping up) with tight Newton
  tolerances: full Newton with KLU is the reference; modified Newton (Adaptive) with
  matrix-free residual-only iterations, with assembled ones, and with MUMPS, UMFPACK, CG+AMG
  and GMRES+AMG give the same joint motion, stresses and deflections to a small fraction of each
  history's range (1e-8); the residual-only runs form far fewer tangents than they iterate;
- CG+AMG with the six rigid-body modes on 1 x 1 and 2 x 2 elements across (5,265 and 14,625
  DoFs), two increments: the mean CG iterations per solve stay below the bounds measured
  with margin (doc/benchmarks.md has the family up to 4 x 4)."""
import json
import os

import numpy as np
from _harness import run, prm, check_below, finish

short = ['Time integration/End time=0.01', 'Output/VTU interval=0',
         'Newton/Residual tolerance=1e-10', 'Newton/Correction tolerance=1e-10',
         'Newton/Maximum iterations=30']
columns = ['B_ux', 'B_uy', 'C_ux', 'C_uy', 'P1_vm', 'Q1_vm', 'L1_vm', 'P1_defl', 'Q1_defl',
           'L1_defl', 'E_int', 'E_kin']


def info(name):
    path = os.path.join(os.getcwd(), 'regression_output', name, 'run_info.json')
    return json.load(open(path))


reference = run(prm('three_bar.prm'), 'solvers_full_newton',
                short + ['Newton/Tangent update=Every iteration'])
variants = {
    'KLU, modified Newton, matrix-free residuals': ['Newton/Residual evaluation=Matrix-free'],
    'KLU, modified Newton, assembled residuals': ['Newton/Residual evaluation=Assembled'],
    'MUMPS, modified Newton': ['Linear solver/Type=MUMPS'],
    'UMFPACK, modified Newton': ['Linear solver/Type=UMFPACK'],
    'CG+AMG, modified Newton': ['Linear solver/Type=CG+AMG',
                                'Linear solver/Relative tolerance=1e-13'],
    'GMRES+AMG, modified Newton': ['Linear solver/Type=GMRES+AMG',
                                   'Linear solver/Relative tolerance=1e-13'],
}
for k, (label, sets) in enumerate(variants.items()):
    name = f'solvers_variant_{k}'
    h = run(prm('three_bar.prm'), name, short + ['Newton/Tangent update=Adaptive'] + sets)
    worst = max(np.abs(h[c] - reference[c]).max() / np.ptp(reference[c]) for c in columns)
    check_below(f'{label} vs full Newton + KLU: max |difference| / range', worst, 1e-8)
    if k < 2:
        i = info(name)
        check_below(f'{label}: tangents formed / Newton iterations',
                    i['factorizations'] / i['newton_iterations'], 0.5)

# AMG iterations across the section (two increments each).
bounds = {1: 80, 2: 160}
for n_across, bound in bounds.items():
    name = f'solvers_amg_{n_across}x{n_across}'
    run(prm('three_bar.prm'), name,
        ['Mesh/Elements across=%d' % n_across, 'Time integration/End time=5e-4',
         'Output/VTU interval=0', 'Linear solver/Type=CG+AMG'])
    i = info(name)
    mean = i['linear_iterations'] / i['linear_solves']
    print(f'  {n_across} x {n_across} across: {i["dofs"]} DoFs, {i["linear_solves"]:.0f} solves, '
          f'{mean:.1f} CG iterations per solve')
    check_below(f'CG+AMG iterations per solve, {n_across} x {n_across} across', mean, bound)
finish()
