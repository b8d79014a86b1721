"""Plot a flexmbd history.csv: energies, probe displacements and station von Mises stresses,
as PNG files next to it (energies.png, displacements.png, von_mises.png).

usage: plot_history.py history.csv [--probes B,C] [--stations P1,Q1,L1]
(default: every probe and station in the file)"""
import os
import sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from history import read_history  # noqa: E402

path = sys.argv[1]
chosen = {'--probes': None, '--stations': None}
for flag in chosen:
    if flag in sys.argv:
        chosen[flag] = sys.argv[sys.argv.index(flag) + 1].split(',')
out = os.path.dirname(os.path.abspath(path))
h = read_history(path)
t = h['time']

fig, ax = plt.subplots(figsize=(7, 4))
for name in ['W_ext', 'E_kin', 'E_int', 'E_joint', 'E_damp', 'E_total']:
    if name in h and abs(h[name]).max() > 0:
        ax.plot(t, h[name], label=name)
ax.set_xlabel('time (s)')
ax.set_ylabel('energy (model units; mJ for mm-t-s)')
ax.legend()
ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(os.path.join(out, 'energies.png'), dpi=120)

probes = chosen['--probes'] or sorted({c[:-3] for c in h if c.endswith('_ux')})
if probes:
    fig, ax = plt.subplots(figsize=(7, 4))
    for p in probes:
        ax.plot(t, h[p + '_ux'], label=p + ' u_x')
        ax.plot(t, h[p + '_uy'], '--', label=p + ' u_y')
    ax.set_xlabel('time (s)')
    ax.set_ylabel('displacement (length)')
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, 'displacements.png'), dpi=120)

stations = [s + '_vm' for s in chosen['--stations']] if chosen['--stations'] else \
    [c for c in h if c.endswith('_vm')]
if stations:
    fig, ax = plt.subplots(figsize=(7, 4))
    for s in stations:
        ax.plot(t, h[s], label=s[:-3])
    ax.set_xlabel('time (s)')
    ax.set_ylabel('von Mises stress (MPa for mm-t-s)')
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, 'von_mises.png'), dpi=120)
print('plots written to', out)
