"""The spin-up of a hinged beam with one reduced body (prm/spin_up_rom.prm: 16 Q2 along, N = 10
clamped modes, multibody HHT dt = 0.005 s, 20 s) against the FE reference
tests/regression/expected/spin_up_fe_w6.csv (prm/spin_up.prm, 16 along, dt = 0.005 s; doc/
benchmarks.md, "Spin-up of a hinged beam"), ws = 6 rad/s:

- with geometric stiffening (doc/theory.md Sec. 9.3): the peak lag min TIP_frame_uy within 1 % of
  the FE's -573.05 mm (measured 0.68 %), at the same time within 0.1 s, and the residual
  vibration after Ts (half the peak-to-peak of TIP_frame_uy) within 1 mm of the FE's 3.53 mm
  (measured 3.14 mm, 0.40 mm below); the hub follows theta_p(t) exactly (a constraint: 1e-9 rad);
- with the linear modes alone (Reduction/Geometric stiffening = false), the expected failure of
  the linear floating-frame model: its modes soften under the spin (lambda - ws^2 < 0 past the
  first bending frequency 3.80 rad/s) and nothing stiffens them, so the lag runs away from the
  FE one. In flexmbd's frame (at the centre of mass, turned by the exact rigid-body equations)
  the part of the lag that the frame takes is stiffened by the exact centrifugal moment, so at
  ws = 6 the run stays bounded but wrong: it departs from the FE history (by 10 % of the FE peak)
  between 5 and 8 s (measured 6.6 s), overshoots the FE peak by more than 10 % (18 %) and lags
  longer; at ws = 10 it is unstable: |TIP_frame_uy| passes twice the stiffened run's peak;
- in the frame attached to the hub (Floating frame = Attached to interface, the modes of the beam
  clamped there, doc/theory.md Sec. 10): with stiffening the peak lag within 1 % of the FE one
  (measured 0.38 %) at the same time within 0.1 s (its residual vibration, 6.9 mm against the
  FE's 3.5, is reported, not checked: outside the mean-axis test's 1 mm, doc/benchmarks.md); with the linear modes the textbook divergence: the lag
  departs from the FE one (10 % of its peak) before the mean-axis model does (measured 5.06 s),
  passes 1000 x the FE peak by 13 s, and grows at the rate sqrt(w(t)^2 - w_1^2) of the softened
  first clamped mode, w_1 = 3.80 rad/s (Euler-Bernoulli), within 3 % over [12, 13] s."""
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

# The frame attached to the hub interface (Body BEAM/Floating frame = Attached to interface): the
# textbook setting, modes of the beam clamped at the hub, the frame turned by the driver.
attached = ['Body BEAM/Floating frame=Attached to interface', 'Body BEAM/Frame interface=BAR_LEFT']
hub_stiff = run(prm('spin_up_rom.prm'), 'spin_up_rom_attached', sets + attached)
ma = metrics(hub_stiff, ws)
check_close('attached, stiffening: peak lag min TIP_frame_uy (mm)', ma['uy_min'], ref['uy_min'], 0.01)
check_below('attached, stiffening: time of the peak lag vs FE (s)', abs(ma['t_min'] - ref['t_min']), 0.1)
print(f'  attached, stiffening: residual vibration {ma["residual"]:.3f} mm (FE {ref["residual"]:.3f}; '
      'not checked, doc/benchmarks.md)')
check_below('attached, stiffening: max |HUB_angle - theta_p(t)| (rad)', ma['angle_error'], 1e-9)

# Linear modes: the first in-plane bending mode's stiffness lambda_1 - w^2 turns negative once the
# spin w(t) passes its clamped frequency w_1, and nothing restores it: |uy| grows like
# exp(int sqrt(w^2 - w_1^2) dt). Up to 13 s (|uy| ~ 1e10 mm; beyond, HHT's absolute Newton
# tolerance cannot be met in double precision and the run stops at 15.2 s).
hub_linear = run(prm('spin_up_rom.prm'), 'spin_up_rom_attached_linear',
                 sets + attached + ['Reduction/Geometric stiffening=false', 'Time integration/End time=13'])
t_hub = departure(hub_linear, 0.1)
print(f'  attached, linear modes: departs from the FE lag (10 % of its peak) at t = {t_hub:.2f} s')
check_below('attached, linear modes: departs before the mean-axis linear model, t - t_mean_axis',
            t_hub - t_off, 0.0)
t, uy = hub_linear['time'], np.abs(hub_linear['TIP_frame_uy'])
check_below('attached, linear modes: -|uy(13 s)| / (1000 |FE peak|) (runs away, > 1)',
            -uy[-1] / (1000 * abs(ref['uy_min'])), -1.0)
# Growth rate over [12, 13] s against sqrt(w^2 - w_1^2) at the window's middle, w_1 the
# Euler-Bernoulli cantilever's 1.8751^2 sqrt(EI / (rho A L^4)) (EI = 1.4e4 N m^2, rho A = 1.2
# kg/m, L = 10 m) and w(t) the driver's rate.
Ts = 15.0
w_1 = 1.875104 ** 2 * np.sqrt(1.4e4 / (1.2 * 10.0 ** 4))
i, j = np.searchsorted(t, 12.0), np.searchsorted(t, 13.0 - 1e-9)
w_mid = ws / Ts * (12.5 - Ts / (2 * np.pi) * np.sin(2 * np.pi * 12.5 / Ts))
check_close('attached, linear modes: growth rate of ln|uy| over [12, 13] s vs sqrt(w^2 - w_1^2) (1/s)',
            np.log(uy[j] / uy[i]) / (t[j] - t[i]), np.sqrt(w_mid ** 2 - w_1 ** 2), 0.03)
finish()
