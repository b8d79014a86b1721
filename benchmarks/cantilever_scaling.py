"""Benchmark (not a test): the dynamic cantilever of prm/cantilever_dynamic.prm (HHT, TL, Q2,
large tip pulse) on three meshes, 0.02 s at dt = 5e-4 (40 increments). Reports DoFs,
increments, Newton iterations, and wall time per increment split into assembly, linear solver
and output, from run_info.json. Writes the table to stdout as Markdown.

usage: /usr/bin/python3 benchmarks/cantilever_scaling.py build/flexmbd [output_root]"""
import json
import os
import subprocess
import sys

flexmbd = sys.argv[1]
root = sys.argv[2] if len(sys.argv) > 2 else 'output/benchmarks'
here = os.path.dirname(os.path.abspath(__file__))
prm = os.path.join(here, '..', 'prm', 'cantilever_dynamic.prm')
meshes = [(16, 1), (32, 2), (64, 2)]
print('| mesh (along x across^2) | DoFs | linear solver | increments | Newton iterations | wall s | '
      'assembly ms/incr | solver ms/incr | output ms/incr | total ms/incr |')
print('|---|---|---|---|---|---|---|---|---|---|')
for (along, across), solver in [(m, s) for m in meshes for s in ('KLU', 'UMFPACK')]:
    out = os.path.join(root, f'cantilever_{along}x{across}_{solver}')
    cmd = [flexmbd, 'run', prm, '--set', f'Output directory={out}',
           '--set', f'Mesh/Elements along={along}', '--set', f'Mesh/Elements across={across}',
           '--set', 'Time integration/End time=0.02', '--set', 'Output/VTU interval=0.01',
           '--set', f'Linear solver/Type={solver}']
    subprocess.run(cmd, check=True, capture_output=True,
                   env=dict(os.environ, OPENBLAS_NUM_THREADS='1'))
    info = json.load(open(os.path.join(out, 'run_info.json')))
    n = info['increments']
    ms = lambda key: 1000 * info[key] / n  # noqa: E731
    print(f'| {along} x {across}x{across} | {info["dofs"]} | {solver} | {n} | {info["newton_iterations"]} | '
          f'{info["wall_seconds"]:.2f} | {ms("assembly_seconds"):.1f} | {ms("solver_seconds"):.1f} | '
          f'{ms("output_seconds"):.1f} | {ms("wall_seconds"):.1f} |')
