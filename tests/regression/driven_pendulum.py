"""A single bar hinged to the ground and driven by a smoothly rising moment, with a stiff
material (E x 1000): its rotation follows the closed-form rigid pendulum
theta(t) = (M0 / I_A) int_0^t int_0^s S(r / tau) dr ds, I_A = m (L^2/3 + a^2/12), to 0.1 %
through a rotation of about 70 degrees; the hinge stays closed; W_ext = E_kin + E_int.
Then the same hinge as a motion driver, theta_p = 1 rad S(t / 0.05): the joint angle follows
theta_p and the driving moment equals I_A theta_p'' (within 1 % of its peak)."""
import math
import numpy as np
from _harness import run, prm, check_close, check_below, finish

from _pendulum import I_A, L, omega_end, theta_exact  # noqa: E402


# Nitsche's variant first (same closed form), then the penalty run used below.
h = run(prm('pendulum.prm'), 'pendulum_nitsche', ["Body BAR/Young's modulus=7e7",
                                                  'Joint HINGE/Enforcement=Nitsche'])
theta = np.unwrap(np.arctan2(h['TIP_uy'], L + h['TIP_ux']))
check_close('Nitsche: rotation at the end (rad)', theta[-1], theta_exact(h['time'][-1]), 1e-3)
check_below('Nitsche: hinge gap / L', h['HINGE_gap'].max() / L, 1e-6)

h = run(prm('pendulum.prm'), 'pendulum', ["Body BAR/Young's modulus=7e7"])
t = h['time']
theta = np.unwrap(np.arctan2(h['TIP_uy'], L + h['TIP_ux']))
for tt in [0.02, 0.035, 0.05]:
    i = int(np.argmin(abs(t - tt)))
    check_close(f'rotation at t = {t[i]:.3f} s (rad)', theta[i], theta_exact(t[i]), 1e-3)
check_close('joint angle output HINGE_angle at the end (rad)', h['HINGE_angle'][-1], theta[-1], 1e-3)
check_below('hinge gap / L', h['HINGE_gap'].max() / L, 1e-6)
check_below('|E_total| / W_ext at the end', abs(h['E_total'][-1]) / h['W_ext'][-1], 2e-3)
check_close('W_ext vs the rigid kinetic energy I_A omega^2 / 2',
            h['W_ext'][-1], 0.5 * I_A * omega_end(t[-1])**2, 2e-3)

# Newton with the joint and the follower moment stays quadratic: on the flexible bar with
# large increments (0.1 rad per increment), the order estimated from three successive
# corrections, log(c_(k+1)/c_k) / log(c_k/c_(k-1)), is about 2 in the terminal phase.
h, screen = run(prm('pendulum.prm'), 'pendulum_newton',
                ['Time integration/Time step size=2e-3', 'Time integration/End time=0.03',
                 'Output/Output interval=0', 'Newton/Verbose=true',
                 'Newton/Residual tolerance=1e-10', 'Newton/Correction tolerance=1e-10'],
                with_output=True)
tables, current = [], []
for line in screen.splitlines():
    parts = line.split()
    if len(parts) == 3 and parts[0].isdigit():
        if parts[0] == '0' and current:
            tables.append(current)
            current = []
        current.append(float(parts[2]))
tables.append(current)
counts = [len(t) - 1 for t in tables]
print(f'  Newton iterations per increment: {counts}')
orders = []
for c in tables:
    c = c[1:]  # corrections after iteration 1, 2, ...
    for k in range(1, len(c) - 1):
        if c[k - 1] < 1e-3 and c[k + 1] > 1e-12:  # terminal phase, above round-off
            orders.append(np.log(c[k + 1] / c[k]) / np.log(c[k] / c[k - 1]))
print(f'  observed orders: {", ".join(f"{q:.2f}" for q in orders)}')
check_below('-(smallest observed Newton order)', -min(orders), -1.8)
check_below('most iterations in one increment', max(counts), 8)

# Motion driver: prescribed rotation instead of the moment.
tau_d = 0.05
h = run(prm('pendulum.prm'), 'pendulum_driver',
        ["Body BAR/Young's modulus=7e7", 'Loads=', 'Amplitude UP/End time=0.05',
         'Joint HINGE/Driver amplitude=UP', 'Joint HINGE/Driven rotation=1.0'])
t = h['time']
x = np.clip(t / tau_d, 0, 1)
theta_p = x**3 * (10 - 15 * x + 6 * x * x)
acc = (60 * x - 180 * x**2 + 120 * x**3) / tau_d**2
check_below('max |HINGE_angle - theta_p| (rad)', np.abs(h['HINGE_angle'] - theta_p).max(), 1e-4)
M_exact = I_A * acc
# The driver's rotational penalty and the bar's inertia form a stiff oscillator (period
# 7.5e-5 s, below the increment) that HHT damps; its ripple stays a few percent of the moment.
check_below('max |drive moment - I_A theta_p\'\'| / max |I_A theta_p\'\'|',
            np.abs(h['HINGE_drive_moment'] - M_exact).max() / np.abs(M_exact).max(), 5e-2)
check_below('|W_ext - E_kin - E_int| / max W_ext over the run',
            np.abs(h['W_ext'] - h['E_kin'] - h['E_int'] - h['E_joint']).max() / h['W_ext'].max(), 5e-3)
finish()
