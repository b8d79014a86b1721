"""Analysis (not a test): where in frequency the reduced three-bar's midpoint chord deflections
differ from the FE run's (doc/benchmarks.md, "Geometric stiffening in the reduced three-bar").

Splits each deflection history into a slow part (< 30 Hz: the quasi-static bending of the rigid
motion's inertia loads), the 40-70 Hz band (the mechanism's L and Q bending modes, about 47-56
and 57-63 Hz depending on the configuration) and the rest (> 80 Hz, P's bending near 96 Hz),
each by a zero-phase fourth-order Butterworth filter, and prints the RMS of the difference over
the FE peak per part (the issue's measure, rms_over_peak of tests/regression/multibody_flexible.py,
is the total). Then the mean envelope (Hilbert amplitude) of L1's 40-70 Hz band per window.

Both histories need the same fine output interval (2.5e-4 s, every step), e.g.
  build/flexmbd run prm/three_bar.prm --set "Output directory=out/fe" \
      --set "Output/Output interval=2.5e-4" --set "Output/VTU interval=0"
  build/flexmbd run prm/three_bar_rom.prm --set "Output directory=out/rom" \
      --set "Output/Output interval=2.5e-4"

usage: /usr/bin/python3 benchmarks/three_bar_deflection_bands.py FE/history.csv ROM/history.csv..."""
import os
import sys

import numpy as np
from scipy.signal import butter, hilbert, sosfiltfilt

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'scripts'))
from history import read_history  # noqa: E402

fe = read_history(sys.argv[1])
others = [(path, read_history(path)) for path in sys.argv[2:]]
t = fe['time']
fs = 1.0 / (t[1] - t[0])
filters = {'< 30 Hz': butter(4, 30, 'low', fs=fs, output='sos'),
           '40-70 Hz': butter(4, [40, 70], 'band', fs=fs, output='sos'),
           '> 80 Hz': butter(4, 80, 'high', fs=fs, output='sos')}

print('| run | deflection | ' + ' | '.join(filters) + ' | total |')
print('|---|---|' + '---|' * (len(filters) + 1))
for path, h in others:
    for c in ['P1_defl', 'Q1_defl', 'L1_defl']:
        y, y_fe, peak = np.interp(t, h['time'], h[c]), fe[c], abs(fe[c]).max()
        parts = [np.sqrt(np.mean((sosfiltfilt(s, y) - sosfiltfilt(s, y_fe))**2)) / peak
                 for s in filters.values()]
        total = np.sqrt(np.mean((y - y_fe)**2)) / peak
        print(f'| {path} | {c} | ' + ' | '.join(f'{100 * p:.2f} %' for p in parts) + f' | {100 * total:.2f} % |')

band = filters['40-70 Hz']
envelope = [abs(hilbert(sosfiltfilt(band, np.interp(t, h['time'], h['L1_defl']))))
            for h in [fe] + [h for _, h in others]]
print('\nL1_defl, 40-70 Hz band: mean envelope (mm), FE then ' + ', '.join(p for p, _ in others))
for a, b in [(0.02, 0.05), (0.05, 0.10), (0.12, 0.15), (0.15, 0.20), (0.20, 0.24)]:
    m = (t >= a) & (t < b)
    print(f'  {a:.2f}-{b:.2f} s: ' + '  '.join(f'{e[m].mean():.3f}' for e in envelope))
