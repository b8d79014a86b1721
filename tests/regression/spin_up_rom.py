"""The spin-up of a hinged beam with one reduced body (prm/spin_up_rom.prm: 16 Q2 along, N = 10
clamped modes, multibody HHT dt = 0.005 s, 20 s) against the FE reference
tests/regression/expected/spin_up_fe_w6.csv (prm/spin_up.prm, 16 along, dt = 0.005 s; doc/
benchmarks.md, "Spin-up of a hinged beam"), ws = 6 rad/s:

- with geometric stiffening (doc/theory.md Sec. 9.3): the peak lag min TIP_frame_uy within 1 % of
  the FE's -573.05 mm (measured 0.56 %), at the same time within 0.1 s, and the residual
  vibration after Ts (half the peak-to-peak of TIP_frame_uy) within 1 mm of the FE's 3.53 mm
  (measured 0.40 mm); the hub follows theta_p(t) exactly (a constraint: 1e-9 rad);
- with the linear modes alone (Reduction/Geometric stiffening = false), the expected failure of
  the linear floating-frame model: its modes soften under the spin (lambda - ws^2 < 0 past the
  first bending frequency 3.80 rad/s) and nothing stiffens them, so the lag runs away from the
  FE one. In flexmbd's frame (at the centre of mass, turned by the exact rigid-body equations)
  the part of the lag that the frame takes is stiffened by the exact centrifugal moment, so at
  ws = 6 the run stays bounded but wrong: it departs from the FE history (by 10 % of the FE peak)
  between 5 and 8 s (measured 6.6 s), overshoots the FE peak by more than 10 % (18 %) and lags
  longer; at ws = 10 it is unstable: |TIP_frame_uy| passes twice the stiffened run's peak."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _harness import SOURCE, check_below, check_close, finish, prm, run  # noqa: E402
from history import read_history  # noqa: E402
from spin_up import metrics  # noqa: E402

ws = 6.0
reference = read_history(os.path.join(SOURCE, 'tests', 'regression', 'expected', 'spin_up_fe_w6.csv'))
uy_ref = reference['TIP_frame_uy']
after = reference['time'] >= 15.0 - 1e-9
ref = {'uy_min': uy_ref.min(), 't_min': reference['time'][np.argmin(uy_ref)],
       'residual': 0.5 * (uy_ref[after].max() - uy_ref[after].min())}


def departure(h, fraction):
    """First time the lag differs from the FE one by @p fraction of the FE peak."""
    uy = np.interp(reference['time'], h['time'], h['TIP_frame_uy'])
    off = np.abs(uy - uy_ref) > fraction * np.abs(uy_ref).max()
    return reference['time'][np.argmax(off)] if off.any() else np.inf


sets = ['Output/VTU interval=0']
h = run(prm('spin_up_rom.prm'), 'spin_up_rom', sets)
m = metrics(h, ws)
check_close('stiffening: peak lag min TIP_frame_uy (mm)', m['uy_min'], ref['uy_min'], 0.01)
check_below('stiffening: time of the peak lag vs FE (s)', abs(m['t_min'] - ref['t_min']), 0.1)
check_below('stiffening: |residual vibration - FE residual| (mm) '
            f'(reduced {m["residual"]:.3f}, FE {ref["residual"]:.3f})', abs(m['residual'] - ref['residual']), 1.0)
check_below('stiffening: max |HUB_angle - theta_p(t)| (rad)', m['angle_error'], 1e-9)

linear = run(prm('spin_up_rom.prm'), 'spin_up_rom_linear', sets + ['Reduction/Geometric stiffening=false'])
ml = metrics(linear, ws)
t_off = departure(linear, 0.1)
print(f'  linear modes: departs from the FE lag (10 % of its peak) at t = {t_off:.2f} s')
check_below('linear modes: departure time in [5, 8] s, |t - 6.5|', abs(t_off - 6.5), 1.5)
check_below('linear modes: overshoot of the FE peak lag, -(min uy / FE min uy - 1) (> 10 %)',
            -(ml['uy_min'] / ref['uy_min'] - 1), -0.10)
check_below('stiffening departs later: -(t_off stiffening - t_off linear)',
            -(departure(h, 0.1) - t_off), 0.0)

spin_10 = ['Amplitude SPIN/Constants=ws=10, Ts=15']
stiff_10 = run(prm('spin_up_rom.prm'), 'spin_up_rom_10', sets + spin_10)
linear_10 = run(prm('spin_up_rom.prm'), 'spin_up_rom_linear_10',
                sets + spin_10 + ['Reduction/Geometric stiffening=false'])
check_below('ws = 10, linear modes: -max |uy| / (2 max |uy| stiffening) (unstable, > 1)',
            -np.abs(linear_10['TIP_frame_uy']).max() / (2 * np.abs(stiff_10['TIP_frame_uy']).max()), -1.0)
finish()
