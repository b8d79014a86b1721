"""Benchmark (not a test): the short stress-wave analysis over the full 1 ms, explicit
(prm/three_bar_wave.prm) against HHT at dt = 1e-7 (prm/three_bar_wave_hht.prm), default mesh.
Per station along P: the 1 ms peak, the arrival time (first time above 1 % of that peak) and
the largest difference between the two histories; the front speed from a line through the
arrivals; increments and wall times. Writes stress_wave.png (von Mises at P2, P1, P3).

usage: /usr/bin/python3 benchmarks/stress_wave.py build/flexmbd [output_root]"""
import os
import sys

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, '..', 'scripts'))
from three_bar_quantities import (DILATATIONAL_WAVE_SPEED as c_d, SHEAR_WAVE_SPEED as c_s,  # noqa: E402
                                  WAVE_STATIONS as stations, arrival_time, front_speed, run_flexmbd)

flexmbd = sys.argv[1]
root = sys.argv[2] if len(sys.argv) > 2 else 'output/benchmarks'
runs = {}
for name, prm in [('explicit', 'three_bar_wave.prm'), ('HHT', 'three_bar_wave_hht.prm')]:
    out = os.path.join(root, 'wave_' + name)
    runs[name] = run_flexmbd(flexmbd, os.path.join(here, '..', 'prm', prm), out)[:2]
print('| station | s (mm) | peak explicit / HHT (MPa) | arrival explicit / HHT (us) | max abs difference (MPa) | at (us) |')
print('|---|---|---|---|---|---|')
arrivals = {k: [] for k in runs}
he, hi = runs['explicit'][0], runs['HHT'][0]
t = he['time']
for st, s in stations:
    e, i = he[st + '_vm'], hi[st + '_vm']
    a = [arrival_time(h['time'], h[st + '_vm']) for h in (he, hi)]
    for k, x in zip(runs, a):
        arrivals[k].append(x)
    k = np.argmax(np.abs(e - i))
    print(f'| {st} | {s} | {e.max():.1f} / {i.max():.1f} | {a[0] * 1e6:.0f} / {a[1] * 1e6:.0f} | '
          f'{np.abs(e - i).max():.1f} | {t[k] * 1e6:.0f} |')
print()
for k, a in arrivals.items():
    v = front_speed([s for _, s in stations], a)
    info = runs[k][1]
    print(f'- {k}: front speed {v:.0f} m/s = {v / c_s:.3f} c_s = {v / c_d:.3f} c_d; '
          f'{info["increments"]} increments, max |E_total| / max W_ext '
          f'{np.abs(runs[k][0]["E_total"]).max() / runs[k][0]["W_ext"].max():.1e}, wall {info["wall_seconds"]:.1f} s'
          + (f', {info["ns_per_dof_per_step"]:.1f} ns per DoF per step' if 'ns_per_dof_per_step' in info else ''))
try:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for (st, s), color in zip([('P2', 100), ('P1', 200), ('P3', 300)], ('C0', 'C1', 'C2')):
        ax.plot(1e6 * t, he[st + '_vm'], color=color, label=f'{st} (s = {s} mm), explicit')
        ax.plot(1e6 * hi['time'], hi[st + '_vm'], color=color, ls='--', label=f'{st}, HHT dt = 1e-7')
    ax.set_xlabel('time (us)')
    ax.set_ylabel('von Mises, largest over the section (MPa)')
    ax.set_title('Stress wave along P after a 20 us moment rise')
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(root, 'stress_wave.png'), dpi=110)
    print(f'\nwrote {os.path.join(root, "stress_wave.png")}')
except ImportError:
    pass
