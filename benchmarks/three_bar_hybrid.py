#!/usr/bin/python3
"""Substructures among the FE bars of the three-bar (doc/benchmarks.md, "Substructures among
the FE bars"; doc/theory.md Sec. 3.2).

  /usr/bin/python3 benchmarks/three_bar_hybrid.py build/flexmbd [--across 4] [--skip-fe]

Runs, one after the other, in output/benchmarks/three_bar_hybrid/:
 1. prm/three_bar_hybrid.prm (P full FE, Q and L substructures) and prm/three_bar.prm on the
    mesh of --across (default 1 x 1, 32 Q2 along), and compares them: the crank angle, the
    chord deflections (RMS of the difference over the FE peak), the peak von Mises stresses,
    the kinetic energy; wall times from run_info.json (one run each: for a ratio use
    farm-bench).
 2. (1 x 1 only) all three bars substructures against the Multibody analysis' reduced
    three-bar with the same linear modes (prm/three_bar_rom.prm, Reduction/Geometric
    stiffening = false), 16 Q2 along.
--skip-fe reuses an all-FE history already in the output folder (the 4 x 4 run takes minutes).
"""
import argparse
import json
import os
import subprocess
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def history(folder):
    with open(os.path.join(folder, 'history.csv')) as f:
        lines = [line for line in f if not line.startswith('#')]
    names = lines[0].strip().split(',')
    data = np.array([[float(x) for x in line.split(',')] for line in lines[1:]])
    return {n: data[:, k] for k, n in enumerate(names)}


def run(flexmbd, prm, folder, sets):
    cmd = [flexmbd, 'run', os.path.join(ROOT, 'prm', prm), '--set', 'Output directory=' + folder,
           '--set', 'Output/VTU interval=0']
    for s in sets:
        cmd += ['--set', s]
    env = dict(os.environ, OPENBLAS_NUM_THREADS='1')
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if p.returncode != 0:
        sys.exit(f'{prm} failed: {p.stderr[-500:]}')
    info = json.load(open(os.path.join(folder, 'run_info.json')))
    return history(folder), info


def crank(h):
    return np.degrees(np.unwrap(np.arctan2(400 + h['B_uy'], h['B_ux'])))


def compare(label, a, b, what_b):
    n = min(len(a['time']), len(b['time']))
    a = {k: v[:n] for k, v in a.items()}
    b = {k: v[:n] for k, v in b.items()}
    print(f'\n{label} (against {what_b}; RMS of the difference over the peak)')
    print(f'  crank angle: {abs(crank(a)[-1] - crank(b)[-1]):.4f} deg at the end, '
          f'max {abs(crank(a) - crank(b)).max():.4f} deg')
    for c in ('P1_defl', 'Q1_defl', 'L1_defl'):
        rms = np.sqrt(np.mean((a[c] - b[c])**2)) / abs(b[c]).max()
        print(f'  {c}: {100 * rms:.2f} %  (peaks {abs(a[c]).max():.4f} / {abs(b[c]).max():.4f} mm)')
    for s in ('P1', 'P2', 'P3', 'Q1', 'L1'):
        c = s + '_vm'
        print(f'  peak {c}: {a[c].max():.2f} / {b[c].max():.2f} MPa '
              f'({100 * (a[c].max() / b[c].max() - 1):+.2f} %)')
    print(f"  E_kin at the end: {a['E_kin'][-1]:.1f} / {b['E_kin'][-1]:.1f} mJ")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument('flexmbd')
    parser.add_argument('--across', type=int, default=1)
    parser.add_argument('--skip-fe', action='store_true')
    args = parser.parse_args()
    out = os.path.join(ROOT, 'output', 'benchmarks', 'three_bar_hybrid')
    mesh = [f'Mesh/Elements across={args.across}']
    tag = f'{args.across}x{args.across}'
    hybrid, info_h = run(args.flexmbd, 'three_bar_hybrid.prm', os.path.join(out, 'hybrid_' + tag), mesh)
    fe_dir = os.path.join(out, 'fe_' + tag)
    if args.skip_fe and os.path.exists(os.path.join(fe_dir, 'history.csv')):
        fe, info_f = history(fe_dir), json.load(open(os.path.join(fe_dir, 'run_info.json')))
    else:
        fe, info_f = run(args.flexmbd, 'three_bar.prm', fe_dir, mesh)
    compare(f'P FE, Q and L substructures, {tag} across', hybrid, fe, 'the all-FE run')
    for name, info in (('hybrid', info_h), ('all FE', info_f)):
        print(f"  {name}: {info.get('wall_seconds', float('nan')):.1f} s wall, "
              f"{info.get('newton_iterations', '?')} Newton iterations, "
              f"{info.get('factorizations', '?')} factorizations, "
              f"{info.get('krylov_iterations', '?')} GMRES iterations")
    if args.across == 1:
        sixteen = ['Mesh/Elements along=16']
        subs, _ = run(args.flexmbd, 'three_bar_hybrid.prm', os.path.join(out, 'all_substructures'),
                      sixteen + ['Body P/Model=Substructure'])
        rom, _ = run(args.flexmbd, 'three_bar_rom.prm', os.path.join(out, 'multibody_linear'),
                     sixteen + ['Reduction/Geometric stiffening=false'])
        compare('all three bars substructures, 16 Q2 along', subs, rom,
                'the Multibody analysis, the same linear modes')
        fe16, _ = run(args.flexmbd, 'three_bar.prm', os.path.join(out, 'fe_16'), sixteen)
        compare('all three bars substructures, 16 Q2 along', subs, fe16, 'the all-FE run')
        compare('the Multibody analysis, linear modes, 16 Q2 along', rom, fe16, 'the all-FE run')


if __name__ == '__main__':
    main()
