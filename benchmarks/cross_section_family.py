"""Benchmark (not a test): the three-bar refined across the section, 32 Q2 along each bar and
1 x 1, 2 x 2, 4 x 4, 8 x 8 elements across (prm/three_bar.prm, HHT, modified Newton with
matrix-free residual-only iterations). Each mesh runs the full 0.25 s (1,000 increments) when
that is expected to take under 15 minutes, otherwise the first 0.005 s (20 increments); the
per-increment cost of the first 20 increments is compared with the 1 x 1 mesh's.

For each mesh and solver: DoFs, increments, Newton iterations, tangents factorized, wall time,
time in factorizations and in solves, MUMPS's factor entries (fill), the peak memory of the
process, and (full runs) the crank angle at 0.25 s, peak von Mises at P1, Q1, L1 and peak
midpoint deflections, which show whether the 1 x 1 default has converged across the section.
Prints Markdown tables for doc/benchmarks.md.

usage: /usr/bin/python3 benchmarks/cross_section_family.py build/flexmbd [output_root]
       [--across 1,2,4,8] [--short-only]"""
import json
import os
import subprocess
import sys
import time

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, '..', 'scripts'))
from history import read_history  # noqa: E402

flexmbd = sys.argv[1]
args = sys.argv[2:]
root = args[0] if args and not args[0].startswith('--') else 'output/benchmarks'
across = [1, 2, 4, 8]
if '--across' in args:
    across = [int(x) for x in args[args.index('--across') + 1].split(',')]
short_only = '--short-only' in args
prm = os.path.join(here, '..', 'prm', 'three_bar.prm')
FULL_BUDGET = 15 * 60.0  # seconds: run the full 0.25 s only below this estimate


def run(n_across, solver, end_time):
    """One run; returns run_info, the history and the peak resident memory (MB)."""
    out = os.path.join(root, f'across_{n_across}_{solver}_{end_time:g}')
    cmd = [flexmbd, 'run', prm, '--set', f'Output directory={out}',
           '--set', f'Mesh/Elements across={n_across}', '--set', f'Linear solver/Type={solver}',
           '--set', f'Time integration/End time={end_time}', '--set', 'Output/VTU interval=0']
    process = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                               env=dict(os.environ, OPENBLAS_NUM_THREADS='1'))
    _, status, usage = os.wait4(process.pid, 0)
    if status != 0:
        raise SystemExit(f'flexmbd failed ({status}): ' + ' '.join(cmd) + '\n' +
                         process.stderr.read().decode()[-2000:])
    info = json.load(open(os.path.join(out, 'run_info.json')))
    return info, read_history(os.path.join(out, 'history.csv')), usage.ru_maxrss / 1024.0


def solvers_for(n_across):
    # KLU only where its fill stays small (one or two elements across).
    return ['KLU', 'MUMPS'] if n_across <= 2 else ['MUMPS']


rows, physics = [], []
per_increment_1x1 = None
for n in across:
    for solver in solvers_for(n):
        start = time.time()
        info, h, memory = run(n, solver, 0.005)
        # The per-increment cost is compared over the same 20 increments on every mesh.
        short_per_increment = info['wall_seconds'] / info['increments']
        if n == 1 and solver == 'KLU':
            per_increment_1x1 = short_per_increment
        per_increment = short_per_increment
        end_time = 0.005
        estimate = per_increment * 1000
        if not short_only and estimate < FULL_BUDGET:
            info, h, memory = run(n, solver, 0.25)
            end_time = 0.25
            per_increment = info['wall_seconds'] / info['increments']
            crank = np.degrees(np.unwrap(np.arctan2(400 + h['B_uy'], h['B_ux'])))
            physics.append((n, solver, info['dofs'], crank[-1],
                            [h[s + '_vm'].max() for s in ('P1', 'Q1', 'L1')],
                            [np.abs(h[s + '_defl']).max() for s in ('P1', 'Q1', 'L1')]))
        ratio = short_per_increment / per_increment_1x1 if per_increment_1x1 else float('nan')
        fill = info.get('factor_nonzeros', 0)
        rows.append(f'| {n} x {n} | {solver} | {info["dofs"]:,} | {end_time:g} s | '
                    f'{info["increments"]} | {info["newton_iterations"]} | '
                    f'{info["factorizations"]} | {info["wall_seconds"]:.1f} | '
                    f'{info["factorization_seconds"]:.1f} | {info["linear_solve_seconds"]:.1f} | '
                    f'{info["assembly_seconds"]:.1f} | '
                    f'{(f"{fill / 1e6:.1f} M" if fill else "-")} | {memory:.0f} | '
                    f'{1000 * per_increment:.0f} ms | {ratio:.1f} |')
        print(rows[-1], flush=True)
        if estimate >= FULL_BUDGET:
            print(f'  ({n} x {n}, {solver}: full 0.25 s estimated at {estimate / 60:.0f} min, '
                  'short run only)', flush=True)

print('\n| across | solver | DoFs | simulated | increments | Newton it. | factorizations | '
      'wall s | factorize s | solve s | assembly s | factor entries | peak memory MB | '
      'per increment | first 20 / 1 x 1 |')
print('|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|')
print('\n'.join(rows))
if physics:
    print('\n| across | solver | DoFs | crank 0.25 s (deg) | max vM P1 / Q1 / L1 (MPa) | '
          'max defl P1 / Q1 / L1 (mm) |')
    print('|---|---|---|---|---|---|')
    for n, solver, dofs, crank, vm, defl in physics:
        print(f'| {n} x {n} | {solver} | {dofs:,} | {crank:.3f} | '
              + ' / '.join(f'{x:.1f}' for x in vm) + ' | '
              + ' / '.join(f'{x:.3f}' for x in defl) + ' |')
