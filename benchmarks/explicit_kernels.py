"""Benchmark (not a test): the explicit force kernels side by side on the three-bar
(prm/three_bar_explicit.prm, Q2): the Scalar kernel (deal.II MatrixFree) against Automatic (the
widest SIMD path this processor has), on 1 and 2 threads of one process and on 2 MPI ranks of
one thread each, for the default mesh (1 x 1 across, 5265 DoFs) and the refined ones (2 x 2,
4 x 4 across), each over a short end time. The runs of one row alternate kernel by kernel and
are repeated; the median of ns per DoF per increment (run_info.json: wall time of the stepping
loop, outputs and stable-increment refreshes excluded) is printed with the ratio
Scalar / Automatic. Prints a Markdown table for doc/benchmarks.md.

usage: /usr/bin/python3 benchmarks/explicit_kernels.py build/flexmbd [output_root] [repeats]"""
import json
import os
import shutil
import statistics
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
flexmbd = os.path.abspath(sys.argv[1])
root = os.path.abspath(sys.argv[2] if len(sys.argv) > 2 else 'output/benchmarks/explicit_kernels')
repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 3
prm = os.path.join(here, '..', 'prm', 'three_bar_explicit.prm')
launcher = shutil.which('mpiexec') or shutil.which('mpirun')


def run(kernel, across, end, threads, ranks):
    out = os.path.join(root, f'{kernel}_{across}_{threads}t_{ranks}r')
    cmd = [flexmbd, 'run', prm, '--set', f'Output directory={out}', '--set', f'Mesh/Elements across={across}',
           '--set', f'Time integration/End time={end}', '--set', 'Output/VTU interval=0',
           '--set', f'Explicit/Force kernel={kernel}', '--set', 'Explicit/Refresh interval=0']
    env = dict(os.environ, OPENBLAS_NUM_THREADS='1', DEAL_II_NUM_THREADS=str(threads))
    if ranks > 1:
        cmd = [launcher, '-n', str(ranks), '--oversubscribe'] + cmd
        env.update(OMPI_ALLOW_RUN_AS_ROOT='1', OMPI_ALLOW_RUN_AS_ROOT_CONFIRM='1')
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if p.returncode != 0:
        raise SystemExit(p.stdout[-2000:] + p.stderr)
    info = json.load(open(os.path.join(out, 'run_info.json')))
    return info


print('| mesh across | DoFs | increments | process | Scalar ns/DoF/incr | Automatic ns/DoF/incr | Automatic path | Scalar / Automatic |')
print('|---|---|---|---|---|---|---|---|')
for across, end in ((1, 0.004), (2, 0.002), (4, 0.0005)):
    for threads, ranks in ((1, 1), (2, 1), (1, 2)):
        ns = {'Scalar': [], 'Automatic': []}
        for _ in range(repeats):
            for kernel in ns:
                info = run(kernel, across, end, threads, ranks)
                ns[kernel].append(info['ns_per_dof_per_step'])
        s, a = statistics.median(ns['Scalar']), statistics.median(ns['Automatic'])
        process = f'{threads} thread{"s" if threads > 1 else ""}' if ranks == 1 else f'{ranks} MPI ranks'
        print(f'| {across} x {across} | {info["dofs"]} | {info["increments"]} | {process} | {s:.1f} | {a:.1f} | '
              f'{info["explicit_force_kernel"]} | {s / a:.2f} |', flush=True)
