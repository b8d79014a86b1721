"""Krylov-accelerated modified Newton (Newton/Tangent update = Krylov; doc/theory.md Sec. 4.3)
against full Newton on the same inputs, and what run_info.json reports of it:

 - the three-bar (prm/three_bar.prm, 5265 DoFs, HHT, KLU, matrix-free residual) to 0.02 s
   (80 increments): every in-plane history column within 3e-6 of the full Newton run's, as a
   fraction of the largest |value| of its quantity (all velocities, all stresses, ...) (full and modified Newton converge to |R|/scale <= 1e-6, so their answers
   differ by that order; the Adaptive run's difference is printed beside it); fewer renewals
   than the Adaptive run's factorizations, and fewer Newton iterations; every GMRES solve within
   its iteration limit (no forced renewal), 1 to 20 iterations per solve on average; the
   renewal cost measured (a positive number of iterations, with its seconds);
 - the corotated preconditioner (Krylov preconditioner = Corotated, the default; theory
   Sec. 4.4) against the kept tangent alone, on the three-bar with 8 Q2 per bar (1377 DoFs)
   over the full 0.25 s (the bars turn by up to 330 deg), both with Renewal cost = 40 (about
   what is measured here) so that neither depends on timings: at most 0.85 times the GMRES
   iterations and 0.8 times the renewals (measured: 0.67 and 0.64), and the same answer
   (3e-6 of each quantity, as above);
 - static load stepping (prm/elastica_static.prm, 10 load steps of the elastica) and Newmark
   (prm/cantilever_free_vibration.prm, to 0.01 s), each with MUMPS and Renewal cost = 40: the
   tip displacement of every step within 1e-6 of its largest value of the full Newton run's
   for Newmark, 1e-5 for the static elastica (an inexact Newton step stops just below the
   residual tolerance, where full Newton's quadratic last step overshoots it by far: on the
   static elastica without inertia that is 3e-6 of the tip displacement; with Renewal cost =
   20 it is 6e-9, with the Adaptive update 2e-8);
 - on 2 MPI ranks (the three-bar, 4 elements per bar, MUMPS, Renewal cost = 6 so that the
   decisions do not depend on timings): the increments, Newton iterations, GMRES iterations
   and renewals of 1 rank, and the history within 1e-9 (as above)."""
import json
import os

import numpy as np
from _harness import run, prm, check, check_below, finish

KRYLOV = ['Newton/Tangent update=Krylov']


def run_info(name):
    return json.load(open(os.path.join('regression_output', name, 'run_info.json')))


def in_plane(history):
    # E_total, the energy balance's residual, is the round-off of a sum of large terms.
    return [c for c in history if c not in ('time', 'E_total') and
            not c.endswith(('_uz', '_vz', '_Fz', '_tilt', '_Mtilt'))]


def family(column):
    """The quantity of a column: the energies together, else its suffix (ux, vy, Fx, vm...)."""
    return 'energy' if column[:2] in ('E_', 'W_') else column.rsplit('_', 1)[-1]


def largest_difference(reference, other, columns):
    """max over columns of max |other - reference| / scale, and the column; the scale of a
    column is the largest |value| of its quantity in the reference (so a joint's velocity,
    near zero, is judged against the mechanism's velocities, not its own round-off)."""
    scale = {}
    for c in columns:
        scale[family(c)] = max(scale.get(family(c), 0.0), np.max(np.abs(reference[c])))
    worst, where = 0.0, ''
    for c in columns:
        if scale[family(c)] == 0.0:
            continue
        d = np.max(np.abs(np.asarray(other[c]) - np.asarray(reference[c]))) / scale[family(c)]
        if d > worst:
            worst, where = d, c
    return worst, where


# --- the three-bar, full Newton / Adaptive / Krylov
three_bar = prm('three_bar.prm')
short = ['Time integration/End time=0.02', 'Output/VTU interval=0', 'Newton/Residual evaluation=Matrix-free']
full = run(three_bar, 'krylov_full', short + ['Newton/Tangent update=Every iteration'])
adaptive = run(three_bar, 'krylov_adaptive', short + ['Newton/Tangent update=Adaptive'])
# The file fixes Renewal cost = 40; this run measures it.
krylov = run(three_bar, 'krylov_krylov', short + KRYLOV + ['Newton/Renewal cost=Measured'])
columns = in_plane(full)
d_adaptive, c_adaptive = largest_difference(full, adaptive, columns)
d_krylov, c_krylov = largest_difference(full, krylov, columns)
print(f'  Adaptive vs full Newton: {d_adaptive:.3g} of its quantity ({c_adaptive})')
# 3e-6: the measured renewal cost moves the renewals from run to run, and each answer is
# within the Newton tolerance (1e-6) of the exact one.
check_below(f'three-bar: Krylov vs full Newton, of its quantity ({c_krylov})', d_krylov, 3e-6)
i_full, i_adaptive, i_krylov = run_info('krylov_full'), run_info('krylov_adaptive'), run_info('krylov_krylov')
check('three-bar: same increments',
      i_full['increments'] == i_adaptive['increments'] == i_krylov['increments'] == 80,
      f"{i_full['increments']}, {i_adaptive['increments']}, {i_krylov['increments']}")
check_below('three-bar: Krylov renewals / Adaptive factorizations',
            i_krylov['tangent_renewals'] / i_adaptive['factorizations'], 0.99)
check_below('three-bar: Krylov Newton iterations / Adaptive\'s',
            i_krylov['newton_iterations'] / i_adaptive['newton_iterations'], 0.99)
check('three-bar: no forced renewal', i_krylov['forced_renewals'] == 0, str(i_krylov['forced_renewals']))
per_solve = i_krylov['krylov_iterations_per_solve']
check('three-bar: 1 to 20 GMRES iterations per solve', 1.0 <= per_solve <= 20.0, f'{per_solve:.3g}')
check('three-bar: renewal cost measured',
      i_krylov['renewal_cost'] == 'measured' and i_krylov['renewal_cost_iterations'] >= 1.0 and
      i_krylov['renewal_seconds'] > 0 and i_krylov['krylov_iteration_seconds'] > 0,
      f"{i_krylov['renewal_cost_iterations']:.3g} iterations = {i_krylov['renewal_seconds']:.3g} s / "
      f"{i_krylov['krylov_iteration_seconds']:.3g} s")
check('three-bar: the factorizations are the renewals and the initial one',
      i_krylov['factorizations'] == i_krylov['tangent_renewals'] + 1,
      f"{i_krylov['factorizations']} = {i_krylov['tangent_renewals']} + 1")

# --- the corotated preconditioner against the kept tangent, the renewals fixed by cost
FIXED = ['Newton/Renewal cost=40']
whole = ['Mesh/Elements along=8', 'Output/VTU interval=0', 'Newton/Residual evaluation=Matrix-free']
corotated = run(three_bar, 'krylov_corotated', whole + KRYLOV + FIXED)
kept = run(three_bar, 'krylov_kept', whole + KRYLOV + FIXED + ['Newton/Krylov preconditioner=Kept tangent'])
i_corotated, i_kept = run_info('krylov_corotated'), run_info('krylov_kept')
print(f"  GMRES iterations (renewals): corotated {i_corotated['krylov_iterations']:.0f} "
      f"({i_corotated['tangent_renewals']:.0f}), kept tangent {i_kept['krylov_iterations']:.0f} "
      f"({i_kept['tangent_renewals']:.0f})")
check('three-bar: run_info names the preconditioner',
      i_corotated['krylov_preconditioner'] == 'Corotated' and
      i_kept['krylov_preconditioner'] == 'Kept tangent',
      f"{i_corotated['krylov_preconditioner']}, {i_kept['krylov_preconditioner']}")
check_below('three-bar: corotated GMRES iterations / the kept tangent\'s',
            i_corotated['krylov_iterations'] / i_kept['krylov_iterations'], 0.85)
check_below('three-bar: corotated renewals / the kept tangent\'s',
            i_corotated['tangent_renewals'] / i_kept['tangent_renewals'], 0.8)
d_corotated, c_corotated = largest_difference(kept, corotated, in_plane(kept))
check_below(f'three-bar: corotated vs kept tangent, of its quantity ({c_corotated})', d_corotated, 3e-6)

# --- static load stepping and Newmark, MUMPS
for label, input_file, sets, column, bound in [
        ('static (elastica)', 'elastica_static.prm', [], 'TIP_uy', 1e-5),
        ('Newmark (cantilever)', 'cantilever_free_vibration.prm', ['Time integration/End time=0.01'], None,
         1e-6)]:
    base = ['Linear solver/Type=MUMPS', 'Output/VTU interval=0'] + sets
    name = label.split()[0]
    reference = run(prm(input_file), f'krylov_{name}_full', base + ['Newton/Tangent update=Every iteration'])
    accelerated = run(prm(input_file), f'krylov_{name}_krylov', base + KRYLOV + FIXED)
    col = column or [c for c in reference if c.endswith('_uy')][0]
    scale = np.max(np.abs(reference[col]))
    d = np.max(np.abs(np.asarray(accelerated[col]) - np.asarray(reference[col]))) / scale
    check_below(f'{label}: {col} of Krylov vs full Newton, of its largest value', d, bound)
    info = run_info(f'krylov_{name}_krylov')
    check(f'{label}: Krylov ran (GMRES corrections, MUMPS)',
          info['krylov_solves'] > 0 and info['linear_solver'] == 'MUMPS',
          f"{info['krylov_solves']:.0f} corrections, {info['krylov_iterations']:.0f} iterations, "
          f"{info['tangent_renewals']:.0f} renewals")

# --- 1 and 2 MPI ranks, the decisions fixed by a given renewal cost
mpi_sets = ['Mesh/Elements along=4', 'Time integration/End time=0.02', 'Output/VTU interval=0',
            'Linear solver/Type=MUMPS', 'Newton/Renewal cost=6'] + KRYLOV
one = run(three_bar, 'krylov_one_rank', mpi_sets)
two = run(three_bar, 'krylov_two_ranks', mpi_sets, ranks=2)
i1, i2 = run_info('krylov_one_rank'), run_info('krylov_two_ranks')
keys = ['increments', 'newton_iterations', 'krylov_iterations', 'tangent_renewals']
check('2 ranks: the increments, Newton and GMRES iterations and renewals of 1 rank',
      i2['mpi_ranks'] == 2 and all(i1[k] == i2[k] for k in keys),
      ', '.join(f'{k} {i1[k]:.0f}/{i2[k]:.0f}' for k in keys))
d_mpi, c_mpi = largest_difference(one, two, in_plane(one))
check_below(f'2 ranks vs 1: of its quantity ({c_mpi})', d_mpi, 1e-9)
finish()
