"""Large rotation: a free bar with an initial rigid spin (5 rev/s about z through its centre)
keeps its angular velocity, its length and (almost) no strain energy through a full
revolution in the Total and Updated Lagrangian forms. The geometrically linear form, run as a
contrast, cannot rotate: omega x X is a strain-free motion for its small-strain measure, so the
material points fly off along straight tangents and the bar 'grows' without stress (its tip is
1.86 R from the centre after a quarter period, with E_int = 0)."""
import math
import numpy as np
from _harness import run, prm, check_close, check_below, finish

omega, R = 10 * math.pi, 200.0
for form in ['Total Lagrangian', 'Updated Lagrangian']:
    print(form)
    h = run(prm('spinning_bar.prm'), 'spin_' + form.split()[0], [f'Discretization/Formulation={form}',
                                                                 'Output/VTU interval=0'])
    # angle of the tip about the centre, unwrapped
    x = R + h['TIP_ux'] - h['CENTER_ux']
    y = h['TIP_uy'] - h['CENTER_uy']
    theta = np.unwrap(np.arctan2(y, x))
    t = h['time']
    omega_measured = (theta[-1] - theta[0]) / (t[-1] - t[0])
    check_close('mean angular velocity over one revolution (rad/s)', omega_measured, omega, 0.01)
    # instantaneous angular velocity of the tip relative to the centre at the end
    vx, vy = h['TIP_vx'] - h['CENTER_vx'], h['TIP_vy'] - h['CENTER_vy']
    omega_end = (x[-1] * vy[-1] - y[-1] * vx[-1]) / (x[-1]**2 + y[-1]**2)
    check_close('angular velocity at the end (rad/s)', omega_end, omega, 0.01)
    radius = np.sqrt(x**2 + y**2)
    check_below('max |tip radius - R| / R', np.abs(radius - R).max() / R, 1e-3)
    check_below('max E_int / E_kin(0)', h['E_int'].max() / h['E_kin'][0], 1e-3)
    check_below('|E_total - E_total(0)| / E_kin(0)',
                np.abs(h['E_total'] - h['E_total'][0]).max() / h['E_kin'][0], 1e-3)

print('Geometrically linear (contrast)')
h = run(prm('spinning_bar.prm'), 'spin_linear', ['Discretization/Formulation=Geometrically linear',
                                                 'Time integration/End time=0.05',
                                                 'Output/VTU interval=0'])
x = R + h['TIP_ux'] - h['CENTER_ux']
y = h['TIP_uy'] - h['CENTER_uy']
growth = math.hypot(x[-1], y[-1]) / R
print(f'  geometrically linear: tip radius / R = {growth:.4f} after a quarter period '
      f'(straight-line flight gives {math.hypot(1, math.pi / 2):.4f}); '
      f'max E_int / E_kin(0) = {h["E_int"].max() / h["E_kin"][0]:.3g}')
check_close('geometrically linear: tip radius / R after a quarter period (wrong, as expected)',
            growth, math.hypot(1, math.pi / 2), 1e-3)
finish()
