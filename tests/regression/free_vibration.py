"""Cantilever 10 x 10 x 400 mm (Q2, 16 x 1 x 1), the three-bar's material, free vibration from
a mode-like velocity field with Newmark's average acceleration:
- first bending frequency from the tip's zero crossings within 1 % of Euler-Bernoulli's
  f1 = (1.8751^2 / 2 pi L^2) sqrt(EI / rho A) = 30.25 Hz. Timoshenko's shear and rotary-inertia
  correction for L/r = 138.6 lowers it by about 0.04 %; the coarse Q2 mesh stiffens it by a
  few tenths of a percent (30.28 Hz at 64 elements).
- total energy conserved to 1e-6 of its value (no load, no damping)."""
import math
import numpy as np
from _harness import run, prm, check_close, check_below, finish

E, nu, rho, a, L = 70000.0, 0.29, 7.8e-9, 10.0, 400.0
I, A = a**4 / 12, a * a
f_eb = 1.875104**2 / (2 * math.pi * L**2) * math.sqrt(E * I / (rho * A))
r_over_L = math.sqrt(I / A) / L
kappa = 10 * (1 + nu) / (12 + 11 * nu)  # Cowper's factor for a square section
f_timoshenko = f_eb * (1 - 0.5 * (1.875104 * r_over_L)**2 * (1 + E / (kappa * E / (2 * (1 + nu)))))
print(f'Euler-Bernoulli f1 = {f_eb:.4f} Hz, with the Timoshenko correction {f_timoshenko:.4f} Hz')

h = run(prm('cantilever_free_vibration.prm'), 'free_vibration')
t, y = h['time'], h['TIP_uy']
s = np.sign(y[1:])
crossings = [i for i in range(1, len(y) - 1) if y[i] != 0 and np.sign(y[i]) != np.sign(y[i + 1])]
tc = np.array([t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i]) for i in crossings])
f = (len(tc) - 1) / (2 * (tc[-1] - tc[0]))
print(f'zero crossings at {tc}')
check_close('first bending frequency (Hz) vs Euler-Bernoulli', f, f_eb, 0.01)

E_total = h['E_total']
check_below('energy drift (max - min) / E_total(0), Newmark average acceleration',
            (E_total.max() - E_total.min()) / E_total[0], 1e-6)
finish()
