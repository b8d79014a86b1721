"""The three-bar mechanism with E x 1000 (same density) behaves as the rigid linkage of
doc/three_bar.md (Sec. 1.7): the crank angle (chord AB from +x, from the B probe) at 0.10,
0.15 and 0.25 s within 0.2 degrees of 137.6, 199.5 and 332.0, E_int / W_ext < 1e-3, and the
kinetic energy after the moment stops near 18569 mJ. Coarse mesh (8 Q2 per bar), full run."""
import numpy as np
from _harness import run, prm, check_close, check_below, finish

stiff = [f"Body {b}/Young's modulus=7e7" for b in 'PQL']
h = run(prm('three_bar.prm'), 'three_bar_rigid',
        stiff + ['Mesh/Elements along=8', 'Time integration/Time step size=5e-4',
                 'Output/VTU interval=0', 'Stations='])
t = h['time']
crank = np.degrees(np.unwrap(np.arctan2(400 + h['B_uy'], h['B_ux'])))
for tt, ref in [(0.10, 137.6), (0.15, 199.5), (0.25, 332.0)]:
    i = int(np.argmin(abs(t - tt)))
    print(f'  crank angle at {t[i]:.2f} s: {crank[i]:.3f} deg (rigid {ref})')
    check_below(f'|crank({tt}) - {ref}| (deg)', abs(crank[i] - ref), 0.2)
check_below('max E_int / max W_ext', h['E_int'].max() / h['W_ext'].max(), 1e-3)
late = t > 0.11
check_close('kinetic energy after 0.11 s (mJ), rigid 18569', h['E_kin'][late].mean(), 18569.0, 2e-3)
check_below('joint gaps (mm)', max(h[j + '_gap'].max() for j in 'ABCD'), 1e-4)
finish()
