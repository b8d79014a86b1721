"""Every linear solver and Newton variant reaches the same answer on the three-bar, and the AMG
preconditioner's iteration count stays bounded across the section refinement:
- the three-bar's first 0.01 s (40 increments, the drive ramping up) with tight Newton
  tolerances: full Newton with KLU is the reference; modified Newton (Adaptive) with
  matrix-free residual-only iterations, with assembled ones, and with MUMPS, UMFPACK, CG+AMG
  and GMRES+AMG give the same joint motion, stresses and deflections to a small fraction of each
  history's range (1e-8); the residual-only runs form far fewer tangents than they iterate;
- CG+AMG with the six rigid-body modes on 1 x 1 and 2 x 2 elements across (5,265 and 14,625
  DoFs), two increments: the mean CG iterations per solve stay below the bounds measured
  with margin (doc/benchmarks.md has the family up to 4 x 4);
- Linear solver/Type = Automatic (the default, and prm/three_bar.prm's): KLU on the default
  mesh (5,265 rows), MUMPS on 2 x 2 across (14,625 rows, two increments), each printed once in
  the log ("linear solver  Automatic: KLU (5265 rows, ...") and named in run_info.json
  (linear_solver, linear_solver_choice "automatic"); a type that is set is named with
  linear_solver_choice "set"."""
import json
import os

import numpy as np
from _harness import run, prm, check, check_below, finish

short = ['Time integration/End time=0.01', 'Output/VTU interval=0',
         'Newton/Residual tolerance=1e-10', 'Newton/Correction tolerance=1e-10',
         'Newton/Maximum iterations=30']
columns = ['B_ux', 'B_uy', 'C_ux', 'C_uy', 'P1_vm', 'Q1_vm', 'L1_vm', 'P1_defl', 'Q1_defl',
           'L1_defl', 'E_int', 'E_kin']


def info(name):
    path = os.path.join(os.getcwd(), 'regression_output', name, 'run_info.json')
    return json.load(open(path))


reference, log = run(prm('three_bar.prm'), 'solvers_full_newton',
                     short + ['Newton/Tangent update=Every iteration'], with_output=True)


def check_choice(label, name, log, solver, choice, rows):
    i = info(name)
    check(f'{label}: run_info linear_solver {solver}, linear_solver_choice {choice}',
          i['linear_solver'] == solver and i['linear_solver_choice'] == choice,
          f'{i["linear_solver"]}, {i["linear_solver_choice"]}, {i["dofs"]} DoFs')
    lines = [line.strip() for line in log.splitlines() if line.strip().startswith('linear solver')]
    expected = (f'linear solver  Automatic: {solver} ({rows} rows,' if choice == 'automatic'
                else f'linear solver  {solver}')
    check(f'{label}: the log names it once', len(lines) == 1 and lines[0].startswith(expected),
          '; '.join(lines))


check_choice('default mesh, Automatic', 'solvers_full_newton', log, 'KLU', 'automatic', 5265)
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

_, log = run(prm('three_bar.prm'), 'solvers_automatic_2x2',
             ['Mesh/Elements across=2', 'Time integration/End time=5e-4', 'Output/VTU interval=0'],
             with_output=True)
check_choice('2 x 2 across, Automatic', 'solvers_automatic_2x2', log, 'MUMPS', 'automatic',
             14625)
_, log = run(prm('three_bar.prm'), 'solvers_klu_set',
             ['Time integration/End time=5e-4', 'Output/VTU interval=0', 'Linear solver/Type=KLU'],
             with_output=True)
check_choice('KLU set', 'solvers_klu_set', log, 'KLU', 'set', 5265)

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
