"""The explicit force kernels on the three-bar (prm/three_bar_explicit.prm, 8 Q2 per bar, 1 x 1
across, 0.3 ms: about 390 increments, bulk viscosity on) against the scalar kernel (deal.II's
MatrixFree): for each vectorized path this processor runs, every history column within 10x
the round-off noise of the scalar kernel itself, measured here as the difference between its
runs on 1 and on 2 threads (the same arithmetic summed in another order), and within 1e-8 of
the column's range. run_info.json names the path that ran.

The out-of-plane columns (z displacements and velocities, Fz, tilt, Mtilt) of this planar
mechanism are round-off themselves and are left out. A single sweep is compared to 1e-13 by
unit/force_kernels."""
import json
import os

import numpy as np
from _harness import run, prm, check, check_below, finish

common = ['Mesh/Elements along=8', 'Time integration/End time=3e-4', 'Output/VTU interval=0',
          'Output/Output interval=1e-5']
out_of_plane = ('_uz', '_vz', '_Fz', '_tilt', '_Mtilt')


def kernel_run(kernel, threads):
    name = f'force_kernel_{kernel}_{threads}'
    os.environ['DEAL_II_NUM_THREADS'] = str(threads)
    h, log = run(prm('three_bar_explicit.prm'), name, common + [f'Explicit/Force kernel={kernel}'],
                 with_output=True)
    info = json.load(open(os.path.join('regression_output', name, 'run_info.json')))
    return h, info, log


def largest_difference(a, b):
    """The largest |a - b| over a column's range, over the in-plane columns, and its column."""
    worst, where = 0.0, ''
    for c in a:
        if c == 'time' or c.endswith(out_of_plane):
            continue
        span = np.ptp(a[c])
        if span == 0.0:
            continue
        d = np.abs(a[c] - b[c]).max() / span
        if d > worst:
            worst, where = d, c
    return worst, where


scalar, info, _ = kernel_run('Scalar', 2)
check('Scalar: run_info names the path', info['explicit_force_kernel'].startswith('Scalar'),
      info['explicit_force_kernel'])
scalar_1, _, _ = kernel_run('Scalar', 1)
noise, where = largest_difference(scalar_1, scalar)
print(f'  round-off noise of the scalar kernel (1 against 2 threads): {noise:.3g} ({where})')

_, auto_info, auto_log = kernel_run('Automatic', 2)
print('  Automatic runs ' + auto_info['explicit_force_kernel'])
flags = set()
for line in open('/proc/cpuinfo'):
    if line.startswith('flags'):
        flags = set(line.split(':', 1)[1].split())
        break
needs = {'SSE2': {'sse2'}, 'AVX2': {'avx2', 'fma'}, 'AVX-512': {'avx512f', 'fma'}}
widest = [k for k in ('AVX-512', 'AVX2', 'SSE2') if needs[k] <= flags][0]
check('Automatic runs the widest path the processor has', auto_info['explicit_force_kernel'].startswith(widest),
      f'{auto_info["explicit_force_kernel"]}, processor: {widest}')
ran = []
for kernel in ('SSE2', 'AVX2', 'AVX-512'):
    if not needs[kernel] <= flags:
        print(f'  skipped: {kernel} (this processor lacks {" ".join(sorted(needs[kernel] - flags))})')
        continue
    h, info, _ = kernel_run(kernel, 2)
    check(f'{kernel}: run_info names the path', info['explicit_force_kernel'].startswith(kernel),
          info['explicit_force_kernel'])
    d, where = largest_difference(h, scalar)
    check_below(f'{kernel}: largest |history - scalar| / column range ({where})', d,
                max(10.0 * noise, 1e-12))
    check_below(f'{kernel}: the same, absolute bound', d, 1e-8)
    ran.append(kernel)
check('at least the x86-64 baseline (SSE2) ran', 'SSE2' in ran, ', '.join(ran))
finish()
