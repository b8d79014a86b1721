"""Benchmark (not a test): the reduced three-bar with geometric stiffening against the full FE
three-bar (doc/benchmarks.md, "Geometric stiffening in the reduced three-bar"), by the issue's
measure: the RMS over time of |reduced - FE| over the FE peak, for the midpoint chord
deflections and the midpoint von Mises stresses, both written at every step (2.5e-4 s).
- FE: prm/three_bar.prm (32 Q2 per bar, HHT, dt = 2.5e-4), at the moment M0 and, with
  'loads', at M0 / 2, M0 / 4 and 1e-4 M0 (the difference's order in the load).
- Reduced: prm/three_bar_rom.prm (Multibody HHT at the FE step) with N = 2, 4, 8, 12 normal modes
  per bar, the linear modes (Reduction/Geometric stiffening = false) and Multibody BDF (IDA 1e-8);
  with 'loads', N = 4 at the same moments.
Also prints the BDF and HHT energy balance max |E_total| / max W_ext, the integration seconds,
factorizations and Newton iterations of each reduced run (the reduced-model files of the first
run are reused by the others with the same N).

usage: /usr/bin/python3 benchmarks/three_bar_rom_stiffening.py build/flexmbd [output_root] [loads]"""
import json
import os
import subprocess
import sys

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, '..', 'scripts'))
from history import read_history  # noqa: E402

flexmbd = sys.argv[1]
root = sys.argv[2] if len(sys.argv) > 2 and sys.argv[2] != 'loads' else 'output/benchmarks'
with_loads = 'loads' in sys.argv[2:]
prm_dir = os.path.join(here, '..', 'prm')
every_step = ['Output/Output interval=2.5e-4', 'Output/VTU interval=0']


def run(name, prm, sets):
    out = os.path.join(root, 'stiffening_' + name)
    if not os.path.exists(os.path.join(out, 'run_info.json')):
        cmd = [flexmbd, 'run', os.path.join(prm_dir, prm), '--set', f'Output directory={out}']
        for s in every_step + sets:
            cmd += ['--set', s]
        subprocess.run(cmd, check=True, capture_output=True, env=dict(os.environ, OPENBLAS_NUM_THREADS='1'))
    return read_history(os.path.join(out, 'history.csv')), json.load(open(os.path.join(out, 'run_info.json')))


def rom_files(n):
    """The reduced-model files of the first run with n modes (reduction once per N)."""
    first = os.path.join(root, f'stiffening_rom_n{n}')
    return [f'Body {b}/Reduced model file={os.path.join(first, b + ".rom.h5")}' for b in 'PQL'] \
        if os.path.exists(os.path.join(first, 'P.rom.h5')) else []


def modes(n):
    return [f'Body {b}/Number of normal modes={n}' for b in 'PQL']


def moment(scale):
    return [f'Load DRIVE/Vector=0, 0, {2e4 * scale:g}']


def rms_over_peak(h, fe, c):
    return np.sqrt(np.mean((np.interp(fe['time'], h['time'], h[c]) - fe[c])**2)) / abs(fe[c]).max()


def table(fe, runs):
    print('| model | P1 / Q1 / L1 deflection | P1 / Q1 / L1 von Mises | energy balance | integration (s) | '
          'factorizations / Newton iterations |')
    print('|---|---|---|---|---|---|')
    for label, (h, info) in runs:
        d = ' / '.join(f'{100 * rms_over_peak(h, fe, s + "1_defl"):.2f}' for s in 'PQL')
        v = ' / '.join(f'{100 * rms_over_peak(h, fe, s + "1_vm"):.2f}' for s in 'PQL')
        balance = abs(h['E_total']).max() / h['W_ext'].max()
        counts = f"{info.get('factorizations', '')} / {info.get('newton_iterations', '')}"
        print(f"| {label} | {d} % | {v} % | {balance:.1e} | {info['integration_seconds']:.3f} | {counts} |",
              flush=True)


fe = run('fe', 'three_bar.prm', [])[0]
runs = []
for n in (4, 2, 8, 12):
    runs.append((f'stiffening, N = {n}', run(f'rom_n{n}', 'three_bar_rom.prm', modes(n) + rom_files(n))))
runs.append(('linear modes, N = 4', run('rom_linear', 'three_bar_rom.prm',
                                        ['Reduction/Geometric stiffening=false'] + rom_files(4))))
runs.append(('stiffening, N = 4, BDF (IDA 1e-8)',
             run('rom_bdf', 'three_bar_rom.prm', ['Time integration/Scheme=BDF', 'Multibody/Relative tolerance=1e-8',
                                                  'Multibody/Absolute tolerance=1e-8'] + rom_files(4))))
runs.append(('linear modes, N = 4, BDF (IDA 1e-8)',
             run('rom_bdf_linear', 'three_bar_rom.prm',
                 ['Time integration/Scheme=BDF', 'Multibody/Relative tolerance=1e-8',
                  'Multibody/Absolute tolerance=1e-8', 'Reduction/Geometric stiffening=false'] + rom_files(4))))
table(fe, runs)
if with_loads:
    print('\nThe moment scaled (N = 4, stiffening; each against the FE run at the same moment):\n')
    print('| moment | P1 / Q1 / L1 deflection |')
    print('|---|---|')
    for scale in (1e-4, 0.25, 0.5):
        fe_s = run(f'fe_{scale:g}', 'three_bar.prm', moment(scale))[0]
        h = run(f'rom_{scale:g}', 'three_bar_rom.prm', moment(scale) + rom_files(4))[0]
        print(f'| {scale:g} M0 | ' + ' / '.join(f'{100 * rms_over_peak(h, fe_s, s + "1_defl"):.2f}' for s in 'PQL')
              + ' % |', flush=True)
