"""Energy balance of the flexible three-bar over the full 0.25 s with Newmark's average
acceleration (alpha = 0, no numerical dissipation): |E_total| = |E_kin + E_int + E_joint -
W_ext| stays below 0.5 % of max W_ext. Coarse mesh (8 Q2 per bar), dt = 5e-4. Also checks the
work of the moment against its definition, W_ext = int M dtheta_A, from the A joint angle."""
import numpy as np
from _harness import run, prm, check_below, check_close, finish

h = run(prm('three_bar.prm'), 'three_bar_newmark',
        ['Mesh/Elements along=8', 'Time integration/Scheme=Newmark',
         'Time integration/Time step size=5e-4', 'Output/VTU interval=0', 'Stations=P1, Q1, L1'])
W = h['W_ext']
print(f'  max W_ext = {W.max():.1f} mJ, final E_kin = {h["E_kin"][-1]:.1f}, E_int = {h["E_int"][-1]:.1f} mJ')
check_below('max |E_total| / max W_ext (Newmark)', np.abs(h['E_total']).max() / W.max(), 5e-3)
# W_ext from the joint angle: M(t) dtheta, trapezoidal over the output rows.
t, theta = h['time'], h['A_angle']
S = lambda x: np.where(x <= 0, 0, np.where(x >= 1, 1, x**3 * (10 - 15 * x + 6 * x * x)))  # noqa: E731
M = 2e4 * (S(t / 0.01) - S((t - 0.10) / 0.01))
W_angle = np.concatenate([[0], np.cumsum(0.5 * (M[1:] + M[:-1]) * np.diff(theta))])
check_close('W_ext at the end vs int M dtheta_A (mJ)', W[-1], W_angle[-1], 5e-3)
check_below('joint gaps (mm)', max(h[j + '_gap'].max() for j in 'ABCD'), 1e-2)
finish()
