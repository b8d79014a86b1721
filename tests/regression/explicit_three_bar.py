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
from _harness import run, prm, check_below, check_close, finish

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

# Mass scaling to a target increment of 2e-6 s on the 16-element cantilever (all elements alike):
# every element's mass grows by (target / dt_e)^2, the undamped increment by its square root.
base_info = None
scaled_info = {}
for label, target in (('unscaled', 0.0), ('scaled', 2e-6)):
    _, out = run(prm('cantilever_free_vibration.prm'), f'explicit_mass_scaling_{label}',
                 ['Time integration/Scheme=Central difference', 'Time integration/End time=2e-5',
                  'Output/Output interval=1e-5', f'Explicit/Mass scaling target increment={target}'],
                 with_output=True)
    scaled_info[label] = json.load(open(os.path.join('regression_output', f'explicit_mass_scaling_{label}', 'run_info.json')))
    line = [x for x in out.splitlines() if 'integrator' in x][0]
    scaled_info[label]['element'] = float(line.split('element ')[1].split()[0])
    scaled_info[label]['global'] = float(line.split('global ')[2].split()[0])
    if target > 0:
        print('  ' + [x for x in out.splitlines() if 'mass scaling' in x][0].strip())
dt_e = scaled_info['unscaled']['element']
factor = (2e-6 / dt_e) ** 2
mass = 7.8e-9 * 100 * 400
check_close('added mass / model mass', scaled_info['scaled']['added_mass'] / mass, factor - 1, 1e-4)  # dt_e printed to 6 digits
check_close('element increment after scaling (s)', scaled_info['scaled']['element'], 2e-6, 1e-4)
growth = scaled_info['scaled']['global'] / scaled_info['unscaled']['global']
print(f'  undamped global increment {scaled_info["unscaled"]["global"]:.4g} -> {scaled_info["scaled"]["global"]:.4g} s; '
      f'dt_crit {scaled_info["unscaled"]["critical_increment_initial"]:.4g} -> '
      f'{scaled_info["scaled"]["critical_increment_initial"]:.4g} s (xi falls with omega)')
check_close('global increment growth vs sqrt(mass factor) (uniform mesh: every element scaled alike)',
            growth, factor ** 0.5, 1e-3)
finish()
