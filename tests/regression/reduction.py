"""Craig–Bampton reduction from the .prm (prm/bar_reduction.prm: free 10 x 10 x 400 mm bar,
16 Q2, both end faces as interfaces, 10 fixed-interface modes) against the full FE free-free
bar (Analysis = Frequency on the same mesh): six rigid modes, then every flexible mode below 0.6
of the cut-off (the highest fixed-interface frequency) within 1 %. The reduced-model file is
written and is HDF5. A body of the three-bar assembly is reduced free of its joints."""
import csv
import os
import numpy as np
from _harness import run, prm, check_below, check_close, finish


def table(name, file):
    path = os.path.join('regression_output', name, file)
    rows = list(csv.DictReader(line for line in open(path) if not line.startswith('#')))
    return {k: np.array([float(r[k]) if r[k] else np.nan for r in rows]) for k in rows[0]}


run(prm('bar_reduction.prm'), 'reduction_bar', ['Reduction/Mode shape VTU=false'])
red = table('reduction_bar', 'reduced_frequencies.csv')
run(prm('cantilever_frequencies.prm'), 'reduction_full', ['Boundary conditions=', 'Frequency/Number of modes=16',
                                                          'Frequency/Mode shape VTU=false'])
full = table('reduction_full', 'frequencies.csv')
cut_off = np.nanmax(red['fixed_interface_frequency_Hz'])
print(f'  reduced: {len(red["mode"])} modes, fixed-interface cut-off {cut_off:.1f} Hz')
check_below('six rigid modes: largest / first flexible', red['frequency_Hz'][5] / red['frequency_Hz'][6], 1e-3)
compared = 0
for k in range(6, min(len(red['mode']), len(full['mode']))):
    if full['frequency_Hz'][k] < 0.6 * cut_off:
        check_close(f'mode {k + 1} reduced vs full (Hz)', red['frequency_Hz'][k], full['frequency_Hz'][k], 0.01)
        compared += 1
check_below('modes compared (at least 6): -count', -compared, -6)
rom = os.path.join('regression_output', 'reduction_bar', 'BAR.rom.h5')
check_below('reduced-model file written (0 = yes)', 0 if open(rom, 'rb').read(8) == b'\x89HDF\r\n\x1a\n' else 1, 0)

# A body of an assembly is reduced free: the three-bar's joints do not enter its basis. Bar Q
# (480 mm, 32 Q2) against Euler-Bernoulli's free-free first bending frequency.
run(prm('three_bar.prm'), 'reduction_Q', ['Analysis=Reduction', 'Reduction/Body=Q',
                                          'Reduction/Interfaces=Q_B, Q_C', 'Reduction/Mode shape VTU=false'])
q = table('reduction_Q', 'reduced_frequencies.csv')
E, rho, a, L = 70000.0, 7.8e-9, 10.0, 480.0
f_ff = 4.73004074**2 / (2 * np.pi * L**2) * np.sqrt(E * a**4 / 12 / (rho * a * a))
check_below('three-bar body Q: six rigid modes / first flexible', q['frequency_Hz'][5] / q['frequency_Hz'][6], 1e-3)
check_close('three-bar body Q: first flexible mode vs Euler-Bernoulli free-free (Hz)', q['frequency_Hz'][6], f_ff, 0.01)
finish()
