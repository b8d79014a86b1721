"""The short stress-wave analysis (prm/three_bar_wave.prm, default mesh, the full 1 ms,
explicit): the front's arrival at the stations along P (first time the von Mises there exceeds
1 % of its 1 ms peak) grows linearly with the distance from A, at a speed between 0.8 c_s and
1.05 c_d; the energy balance holds. Then explicit against HHT (dt = 1e-7) over the first
0.1 ms (same mesh): the stress histories at s = 50 and 100 mm (P2) within 15 % of their peak.
On a coarse mesh (8 Q2 per bar) the two differ by far more: lumped and consistent mass
disperse the front differently. The full 1 ms comparison is benchmarks/stress_wave.py."""
import numpy as np
from _harness import run, prm, check_below, finish

E, nu, rho = 70000.0, 0.29, 7.8e-9
G = E / (2 * (1 + nu))
c_s = np.sqrt(G / rho) / 1e3                                              # m/s
c_d = np.sqrt(E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)) / rho) / 1e3       # m/s

h = run(prm('three_bar_wave.prm'), 'stress_wave', ['Output/VTU interval=0'])
check_below('max |E_total| / max W_ext', np.abs(h['E_total']).max() / h['W_ext'].max(), 5e-3)
stations = [('P_s050', 50), ('P2', 100), ('P_s150', 150), ('P1', 200), ('P_s250', 250),
            ('P3', 300), ('P_s350', 350)]
t = h['time']
s, arrival = [], []
for name, distance in stations:
    vm = h[name + '_vm']
    i = np.argmax(vm > 0.01 * vm.max())
    s.append(distance)
    arrival.append(t[i])
    print(f'  {name:7s} s = {distance:3d} mm: peak {vm.max():7.2f} MPa, arrival {t[i] * 1e6:6.1f} us')
slope, intercept = np.polyfit(s, arrival, 1)
fit = np.polyval([slope, intercept], s)
speed = 1e-3 / slope  # mm/s -> m/s
print(f'  front speed {speed:.0f} m/s = {speed / c_s:.3f} c_s = {speed / c_d:.3f} c_d '
      f'(c_s = {c_s:.0f}, c_d = {c_d:.0f} m/s)')
check_below('largest arrival-time misfit to the line (us)', 1e6 * np.abs(np.array(arrival) - fit).max(), 5.0)
check_below('0.8 c_s / front speed', 0.8 * c_s / speed, 1.0)
check_below('front speed / 1.05 c_d', speed / (1.05 * c_d), 1.0)

# Explicit against HHT over the first 0.1 ms.
short = ['Time integration/End time=1e-4', 'Output/VTU interval=0', 'Stations=P_s050, P2']
ex = run(prm('three_bar_wave.prm'), 'stress_wave_explicit_short', short)
imp = run(prm('three_bar_wave_hht.prm'), 'stress_wave_hht_short', short)
assert np.allclose(ex['time'], imp['time'])
for name in ['P_s050', 'P2']:
    e, i = ex[name + '_vm'], imp[name + '_vm']
    k = np.argmax(np.abs(e - i))
    print(f'  {name}: peak explicit {e.max():.2f}, HHT {i.max():.2f} MPa; largest difference '
          f'{np.abs(e - i).max():.2f} MPa at t = {ex["time"][k] * 1e6:.0f} us')
    check_below(f'{name}: max |explicit - HHT| / HHT peak', np.abs(e - i).max() / i.max(), 0.15)
finish()
