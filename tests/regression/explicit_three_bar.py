"""Explicit central differences on the three-bar, coarse (8 Q2 per bar) and shortened to 0.05 s
(the moment's rise and 40 ms of its plateau, about 64 000 increments):
 - energy balance |E_total| <= 0.5 % of max W_ext, with E_visc >= 0;
 - against HHT (alpha = -0.05, dt = 2.5e-4) on the same model: the B and C displacement
   histories within 2 % of their motion amplitude;
 - the stable increment: dt = 0.9 dt_crit, dt_crit below the elements' own (Irons) bound.
The full 0.25 s on the default mesh is benchmarks/explicit_three_bar.py."""
import json
import os
import numpy as np
from _harness import run, prm, check_below, finish

common = ['Mesh/Elements along=8', 'Time integration/End time=0.05', 'Output/VTU interval=0',
          'Stations=P1, Q1, L1', 'Output/Output interval=5e-4']
ex, log = run(prm('three_bar_explicit.prm'), 'explicit_three_bar', common, with_output=True)
imp = run(prm('three_bar_explicit.prm'), 'explicit_three_bar_hht', common + [
    'Time integration/Scheme=HHT', 'Time integration/Time step size=2.5e-4',
    'Newton/Tangent update=Adaptive'])
info = json.load(open(os.path.join('regression_output', 'explicit_three_bar', 'run_info.json')))
print('  ' + [l for l in log.splitlines() if 'integrator' in l][0].strip())
print(f'  {info["increments"]} increments, {info["ns_per_dof_per_step"]:.1f} ns per DoF per step')

W = ex['W_ext']
check_below('explicit: max |E_total| / max W_ext', np.abs(ex['E_total']).max() / W.max(), 5e-3)
check_below('explicit: -min E_visc (dissipation >= 0)', -ex['E_visc'].min(), 0.0)
print(f'  E_visc at the end {ex["E_visc"][-1]:.4g} mJ of W_ext {W[-1]:.1f} mJ')
assert np.allclose(ex['time'], imp['time'])
for p in ['B', 'C']:
    for c in ['ux', 'uy']:
        e, i = ex[f'{p}_{c}'], imp[f'{p}_{c}']
        amplitude = i.max() - i.min()
        check_below(f'{p}_{c}: max |explicit - HHT| / motion amplitude ({amplitude:.1f} mm)',
                    np.abs(e - i).max() / amplitude, 0.02)
dt_mean = 0.05 / info['increments']
check_below('mean dt / (0.9 dt_crit)', dt_mean / (0.9 * info['critical_increment_initial']), 1.0 + 1e-9)
check_below('(0.9 dt_crit) / mean dt (the increment is the stable one, minus output cuts)',
            0.9 * info['critical_increment_min'] / dt_mean, 1.05)
finish()
