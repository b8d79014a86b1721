"""Frequency analysis (Analysis = Frequency) against beam theory and rigid-body limits:
 - clamped 10 x 10 x 400 mm bar (16 Q2, 1 x 1): the first bending pair and the second bending
   pair against Euler-Bernoulli (1 %, 2 %), and the first mode's effective mass against the
   cantilever's 0.6131 of the bar's mass (2 %);
 - the same bar free-free: six rigid modes at ~0 Hz, then the first free-free bending pair
   against Euler-Bernoulli's (4.7300/1.8751)^2 times the cantilever's (1 %);
 - the three-bar linkage (8 Q2 per bar, penalty joints): one mechanism mode at ~0 Hz, the
   next ones elastic."""
import csv
import os
import numpy as np
from _harness import run, prm, check_below, check_close, finish

E, nu, rho, a, L = 70000.0, 0.29, 7.8e-9, 10.0, 400.0
I, A = a**4 / 12, a * a
f_eb = lambda beta: beta**2 / (2 * np.pi * L**2) * np.sqrt(E * I / (rho * A))  # noqa: E731


def table(name):
    path = os.path.join('regression_output', name, 'frequencies.csv')
    rows = list(csv.DictReader(line for line in open(path) if not line.startswith('#')))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


run(prm('cantilever_frequencies.prm'), 'frequencies_clamped', ['Frequency/Number of modes=6'])
f = table('frequencies_clamped')
print('  clamped:', ', '.join(f'{x:.3f}' for x in f['frequency_Hz']), 'Hz')
check_close('first bending, y (Hz)', f['frequency_Hz'][0], f_eb(1.87510407), 0.01)
check_close('first bending, z (Hz)', f['frequency_Hz'][1], f_eb(1.87510407), 0.01)
check_close('second bending (Hz)', f['frequency_Hz'][2], f_eb(4.69409113), 0.02)
check_close('second bending, other plane (Hz)', f['frequency_Hz'][3], f_eb(4.69409113), 0.02)
mass = rho * A * L
first_pair = max(f['effective_mass_y'][0] + f['effective_mass_y'][1], f['effective_mass_z'][0] + f['effective_mass_z'][1])
check_close('first bending effective mass / bar mass', first_pair / mass, 0.6131, 0.02)

run(prm('cantilever_frequencies.prm'), 'frequencies_free', ['Boundary conditions=', 'Frequency/Number of modes=8'])
f = table('frequencies_free')
print('  free-free:', ', '.join(f'{x:.3f}' for x in f['frequency_Hz']), 'Hz')
check_below('six rigid modes: largest frequency / first elastic', f['frequency_Hz'][5] / f['frequency_Hz'][6], 1e-3)
check_close('rigid modes: total effective mass x / bar mass', f['effective_mass_x'][:6].sum() / mass, 1.0, 1e-8)
check_close('first free-free bending (Hz)', f['frequency_Hz'][6], f_eb(4.73004074), 0.01)
check_close('first free-free bending, other plane (Hz)', f['frequency_Hz'][7], f_eb(4.73004074), 0.01)

run(prm('three_bar.prm'), 'frequencies_three_bar',
    ['Mesh/Elements along=8', 'Analysis=Frequency', 'Frequency/Number of modes=4',
     'Frequency/Mode shape VTU=false'])
f = table('frequencies_three_bar')
print('  three-bar:', ', '.join(f'{x:.4g}' for x in f['frequency_Hz']), 'Hz')
check_below('mechanism mode: frequency / next mode', f['frequency_Hz'][0] / f['frequency_Hz'][1], 1e-3)
check_below('next mode above 1 Hz (1 / f_2)', 1.0 / f['frequency_Hz'][1], 1.0)
finish()
