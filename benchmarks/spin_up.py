"""Benchmark (not a test): the spin-up of prm/spin_up.prm. Part 'convergence' runs the FE
mesh / time step / enforcement variants at ws = 6; part 'rates' runs the FE model at ws = 4, 6,
10 with the example's settings and writes the ws = 6 reference history (time, TIP_frame_ux/uy/uz,
HUB_drive_moment every 0.02 s) to tests/regression/expected/spin_up_fe_w6.csv; part 'reduced'
runs prm/spin_up_rom.prm (one reduced body) with and without geometric stiffening at the same
rates against the FE runs of 'rates' (run first, or reused from output_root) and draws
spin_up.png (TIP_frame_uy over time). Prints Markdown tables (doc/benchmarks.md, "Spin-up of a
hinged beam").

usage: /usr/bin/python3 benchmarks/spin_up.py build/flexmbd [output_root] [convergence|rates|reduced]"""
import json
import os
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, '..', 'scripts'))
from history import read_history  # noqa: E402
from spin_up import centrifugal_stretch, metrics  # noqa: E402

flexmbd = sys.argv[1]
root = sys.argv[2] if len(sys.argv) > 2 else 'output/benchmarks'
parts = sys.argv[3:] or ['convergence', 'rates']
prm = os.path.join(here, '..', 'prm', 'spin_up.prm')
expected = os.path.join(here, '..', 'tests', 'regression', 'expected', 'spin_up_fe_w6.csv')


def run(name, ws, sets, input_file=prm):
    out = os.path.join(root, 'spin_up_' + name)
    cmd = [flexmbd, 'run', input_file, '--set', f'Output directory={out}', '--set', 'Output/VTU interval=0',
           '--set', f'Amplitude SPIN/Constants=ws={ws}, Ts=15']
    for s in sets:
        cmd += ['--set', s]
    subprocess.run(cmd, check=True, capture_output=True, env=dict(os.environ, OPENBLAS_NUM_THREADS='1'))
    info = json.load(open(os.path.join(out, 'run_info.json')))
    return read_history(os.path.join(out, 'history.csv')), info


def row(label, h, info, ws):
    m = metrics(h, ws)
    wall = info.get('wall_seconds', info.get('wall_time', float('nan')))
    print(f"| {label} | {m['uy_min']:.2f} at {m['t_min']:.2f} s | {m['uy_max']:.3f} at {m['t_max']:.2f} s | "
          f"{m['residual']:.3f} | {m['mean_after']:.3f} | {m['ux_end']:.4f} ({centrifugal_stretch(ws):.4f}) | "
          f"{m['balance']:.1e} | {m['angle_error']:.1e} | {wall:.0f} | {info.get('increments', '')} | "
          f"{info.get('newton_iterations', '')} |", flush=True)


header = ('| {} | TIP_frame_uy min (mm) | max (mm) | residual after Ts (mm) | mean after Ts (mm) | '
          'TIP_frame_ux at 20 s (analytic) (mm) | energy balance / max W_ext | max angle error (rad) | '
          'wall s | increments | Newton iterations |')
if 'convergence' in parts:
    print(header.format('ws = 6: variant'))
    print('|---' * 11 + '|')
    # The example's settings (16 along, dt 0.005, penalty factor 1000) and one change each.
    for label, sets in [('16 along, dt 0.005', []),
                        ('32 along, dt 0.005', ['Mesh/Elements along=32']),
                        ('16 along, dt 0.01', ['Time integration/Time step size=0.01']),
                        ('16 along, dt 0.0025', ['Time integration/Time step size=0.0025']),
                        ('16 along, dt 0.005, penalty factor 100', ['Joint HUB/Penalty factor=100']),
                        ('16 along, dt 0.005, Nitsche', ['Joint HUB/Enforcement=Nitsche'])]:
        h, info = run(label.replace(' ', '_').replace(',', ''), 6, sets)
        row(label, h, info, 6)
if 'rates' in parts:
    print(header.format('ws (rad/s)'))
    print('|---' * 11 + '|')
    for ws in (4, 6, 10):
        h, info = run(f'ws{ws}', ws, [])
        row(str(ws), h, info, ws)
        if ws == 6:
            os.makedirs(os.path.dirname(expected), exist_ok=True)
            columns = ['time', 'TIP_frame_ux', 'TIP_frame_uy', 'TIP_frame_uz', 'HUB_drive_moment']
            with open(expected, 'w') as f:
                f.write('# FE spin-up of prm/spin_up.prm at ws = 6 rad/s, its own settings; written by '
                        'benchmarks/spin_up.py (units mm, t, s)\n')
                f.write(','.join(columns) + '\n')
                for i in range(len(h['time'])):
                    f.write(','.join(f'{h[c][i]:.7g}' for c in columns) + '\n')
if 'reduced' in parts:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    rom_prm = os.path.join(here, '..', 'prm', 'spin_up_rom.prm')
    print('| ws (rad/s) | model | TIP_frame_uy min (mm) at t | residual after Ts (mm) | '
          'peak vs FE | residual - FE (mm) | wall s (integration s) |')
    print('|---' * 7 + '|')
    fig, axes = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    for ax, ws in zip(axes, (4, 6, 10)):
        fe_out = os.path.join(root, f'spin_up_ws{ws}')
        if os.path.exists(os.path.join(fe_out, 'run_info.json')):
            fe = (read_history(os.path.join(fe_out, 'history.csv')),
                  json.load(open(os.path.join(fe_out, 'run_info.json'))))
        else:
            fe = run(f'ws{ws}', ws, [])
        f = metrics(fe[0], ws)
        ax.plot(fe[0]['time'], fe[0]['TIP_frame_uy'], 'k-', lw=2, label='FE (16 Q2 along)')
        for label, sets, style in [('FE', None, None),
                                   ('reduced, geometric stiffening', [], 'C0--'),
                                   ('reduced, linear modes', ['Reduction/Geometric stiffening=false'], 'C3:')]:
            h, info = fe if sets is None else run(f'rom_ws{ws}_' + str(len(sets)), ws, sets, rom_prm)
            m = metrics(h, ws)
            wall = info.get('wall_seconds', float('nan'))
            integration = info.get('integration_seconds')
            print(f"| {ws} | {label} | {m['uy_min']:.2f} at {m['t_min']:.2f} | {m['residual']:.3f} | "
                  f"{(m['uy_min'] / f['uy_min'] - 1) * 100:+.2f} % | {m['residual'] - f['residual']:+.3f} | "
                  f"{wall:.1f}" + (f" ({integration:.2f})" if integration is not None and sets is not None else '')
                  + ' |', flush=True)
            if style:
                ax.plot(h['time'], h['TIP_frame_uy'], style, lw=1.5, label=label)
        ax.set_ylim(1.5 * f['uy_min'], -0.5 * f['uy_min'])
        ax.set_ylabel('TIP_frame_uy (mm)')
        ax.set_title(f'ws = {ws} rad/s')
        ax.grid(True)
    axes[0].legend(loc='lower right')
    axes[-1].set_xlabel('t (s)')
    fig.tight_layout()
    fig.savefig(os.path.join(root, 'spin_up.png'), dpi=90)
