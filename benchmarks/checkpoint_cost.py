"""Benchmark (not a test): what checkpoints cost. The three-bar (prm/three_bar.prm, HHT,
dt = 2.5e-4 s, 0.05 s) on the default mesh and on one refined across the section, once with
checkpoints only at the end and once every 0.5 wall seconds. Prints a markdown table: DoFs,
checkpoints written, seconds spent writing them, wall time of the run, size of one checkpoint.

usage: /usr/bin/python3 benchmarks/checkpoint_cost.py build/flexmbd [output_root]"""
import json
import os
import subprocess
import sys

flexmbd = sys.argv[1]
root = sys.argv[2] if len(sys.argv) > 2 else 'output/benchmarks'
prm = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'prm', 'three_bar.prm')

print('| mesh | DoFs | Checkpoint interval (wall s) | checkpoints | writing (s) | run wall (s) | one checkpoint (MB) |')
print('|---|---|---|---|---|---|---|')
for mesh, sets in [('32 x 1 Q2 per bar', []), ('32 x 2 Q2 per bar', ['Mesh/Elements across=2'])]:
    for interval in [0, 0.5]:
        out = os.path.join(root, f'checkpoint_cost_{len(sets)}_{interval}')
        cmd = [flexmbd, 'run', prm, '--set', f'Output directory={out}', '--set', 'Time integration/End time=0.05',
               '--set', 'Output/VTU interval=0', '--set', f'Output/Checkpoint interval={interval}']
        for s in sets:
            cmd += ['--set', s]
        subprocess.run(cmd, check=True, capture_output=True, env=dict(os.environ, OPENBLAS_NUM_THREADS='1'))
        info = json.load(open(os.path.join(out, 'run_info.json')))
        folder = os.path.join(out, 'checkpoints')
        size = max(os.path.getsize(os.path.join(folder, f)) for f in os.listdir(folder)) / 1e6
        print(f"| {mesh} | {int(info['dofs'])} | {interval} | {int(info['checkpoints'])} | "
              f"{info['checkpoint_seconds']:.3f} | {info['wall_seconds']:.1f} | {size:.2f} |")
