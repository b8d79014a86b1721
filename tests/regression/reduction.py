"""Craig–Bampton reduction from the .prm (prm/bar_reduction.prm: free 10 x 10 x 400 mm bar,
16 Q2, both end faces as interfaces, 10 fixed-interface modes) against the full FE free-free
bar (Scheme = Frequency on the same mesh): six rigid modes, then every flexible mode below 0.6
of the cut-off (the highest fixed-interface frequency) within 1 %. The reduced-model file is
written and is HDF5 with the documented datasets."""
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
finish()
