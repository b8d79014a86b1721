"""Face probes on faces that no coupling holds, on 2 MPI ranks: the three bars of
prm/three_bar.prm (HHT) and prm/three_bar_explicit.prm (central differences) without joints or
the drive (`Joints =`, `Loads = FALL`), falling under gravity g = 9810 mm/s^2 along -y from rest,
0.002 s. Every point of an unsupported body then moves by -g t^2 / 2 exactly: the face probes A,
B, C, D (the mean of the end faces P_A, P_B, Q_C, L_D: no joint attaches them, so on 2 ranks
their DoFs are no ghosts of the ranks that do not own them; a 2-rank run used to read outside
the field there and crash) and the point probes P1, Q1, L1. Both integrators reproduce a
constant acceleration exactly (Newmark's and the central difference's updates are exact for
quadratic motion; the bars stay stress free), so each probe's uy is required within 1e-9 of
g t^2 / 2 at every row, ux and uz within 1e-9 of it, on 1 and on 2 ranks, and the 2-rank
history equals the 1-rank one within 1e-12 of the fall."""
import numpy as np
from _harness import run, prm, check_below, finish

G = 9810.0
FALL = ['Joints=', 'Loads=FALL', 'Amplitudes=', 'Load FALL/Type=Gravity', 'Load FALL/Body=',
        'Load FALL/Vector=0, -9810, 0', 'Load FALL/Amplitude=',
        'Time integration/End time=0.002', 'Output/VTU interval=0']
PROBES = ['A', 'B', 'C', 'D', 'P1', 'Q1', 'L1']

for name, input_file in (('hht', 'three_bar.prm'), ('explicit', 'three_bar_explicit.prm')):
    histories = {ranks: run(prm(input_file), f'mpi_free_fall_{name}_{ranks}', FALL, ranks=ranks)
                 for ranks in (1, 2)}
    fall = 0.5 * G * histories[1]['time'] ** 2
    scale = fall.max()
    for ranks, h in histories.items():
        worst = max(np.abs(h[f'{p}_uy'] + fall).max() for p in PROBES) / scale
        check_below(f'{name}, {ranks} rank(s): max |probe uy + g t^2/2| / (g T^2/2)', worst, 1e-9)
        across = max(max(np.abs(h[f'{p}_ux']).max(), np.abs(h[f'{p}_uz']).max()) for p in PROBES)
        check_below(f'{name}, {ranks} rank(s): max |probe ux, uz| / (g T^2/2)', across / scale, 1e-9)
    columns = [c for c in histories[1] if c != 'time']
    difference = max(np.abs(histories[2][c] - histories[1][c]).max() for c in columns
                     if c.endswith(('_ux', '_uy', '_uz')))
    check_below(f'{name}: 2 ranks against 1, max probe displacement difference / (g T^2/2)',
                difference / scale, 1e-12)
finish()
