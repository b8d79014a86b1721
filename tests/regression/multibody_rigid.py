"""The rigid three-bar (prm/three_bar_rigid.prm: masses and inertias from the mesh, four revolute
joints as constraints) against the rigid-body limit of doc/three_bar.md (Sec. 1.7):
- BDF (IDA): crank angle at 0.10, 0.15, 0.25 s within 0.05 deg of 137.6, 199.5, 332.0; the
  kinetic energy after 0.15 s constant to 1e-6 (relative spread), and near 18569 mJ; the energy
  balance |E_kin - W_ext| / W_ext below 1e-6; the three redundant equations of the closed planar
  loop found; joint gaps (constraint drift) below 1e-6 mm;
- HHT (alpha = -0.05, dt = 1e-4): the same angles, and the kinetic energy after 0.15 s constant
  as far as HHT's numerical damping allows (2e-5).
The converged rigid answer is 137.6046 / 199.4526 / 331.9503 deg (BDF at 1e-11), so the
benchmark's rounded 332.0 is met with 5e-4 deg to spare: HHT at the .prm's dt = 2.5e-4 is 1e-3
deg off."""
import numpy as np
from _harness import run, prm, check_close, check_below, finish

for scheme, energy_bound in [('Multibody BDF', 1e-6), ('Multibody HHT', 2e-5)]:
    h, screen = run(prm('three_bar_rigid.prm'), 'rigid_' + scheme.split()[1],
                    ['Analysis=Multibody', 'Time integration/Scheme=' + scheme.split()[1], 'Time integration/Time step size=1e-4'],
                    with_output=True)
    print(scheme)
    check_below('redundant equations found (3 expected): |n - 3|',
                abs(int(screen.split(' redundant dropped')[0].split()[-1]) - 3) if 'redundant dropped' in screen else 3, 0)
    t = h['time']
    crank = np.degrees(np.unwrap(np.arctan2(400 + h['B_uy'], h['B_ux'])))
    for tt, ref in [(0.10, 137.6), (0.15, 199.5), (0.25, 332.0)]:
        i = int(np.argmin(abs(t - tt)))
        check_below(f'|crank({tt}) - {ref}| (deg), crank {crank[i]:.4f}', abs(crank[i] - ref), 0.05)
    late = t >= 0.15 - 1e-9
    ek = h['E_kin'][late]
    check_below('E_kin after 0.15 s: (max - min) / mean', (ek.max() - ek.min()) / ek.mean(), energy_bound)
    check_close('E_kin after 0.11 s (mJ), rigid 18569', h['E_kin'][t > 0.11].mean(), 18569.0, 1e-4)
    if scheme == 'Multibody BDF':
        check_below('|E_kin - W_ext| / max W_ext', abs(h['E_total']).max() / h['W_ext'].max(), 1e-6)
    check_below('joint gaps (mm)', max(h[j + '_gap'].max() for j in 'ABCD'), 1e-6)
finish()
