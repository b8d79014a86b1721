"""Motion drivers in the multibody solver (prm/pendulum_motion_driver.prm, Analysis =
Multibody): the hinge HINGE turns the bar through theta_p = 1 rad S(t / 0.05), S the smooth step.
- Rigid bar, HHT (dt = 2.5e-4): HINGE_angle = theta_p to the Newton tolerance (1e-9 rad), the
  hinge closed; the energy balance |E_total| / max W_ext below 1e-4 (W_ext holds the driver's
  work, and returns to ~0 when the bar stops); the driving moment against the closed form
  I_A theta_p'' (no gravity): HHT's multipliers are first order in dt (gamma = 1/2 - alpha), so
  the error is a few % and halves with dt (ratio 1.7 .. 2.3).
- Rigid bar, BDF (IDA, tolerances 1e-9): the angle to 1e-9 rad, the driving moment within 1e-4
  of the peak I_A theta_p'' (measured 3.4e-5; the multipliers are algebraic, out of IDA's error
  test, and the step-size control around S's C^2 corner at 0.05 s leaves this), the energy
  balance to 1e-7.
- Reduced bar (prm/pendulum_motion_driver_rom.prm, 4 flexible modes): the angle to 1e-9 rad,
  the energy balance to 1e-3 with the linear modes and with geometric stiffening (measured
  1.8e-4 both, HHT's own: the stiffening's second-order kinematics are conservative; the
  first-order forces they replaced gave 2.1e-3), and the driving moment against the FE run of
  prm/pendulum_motion_driver.prm: rms difference over the drive below 5 % of the peak
  (measured 4.2 % with stiffening, 3.1 % without), peak and the accelerating impulse
  int_0^0.025 M dt within 4 % and 2 % (3.3 %, 0.9 %; without stiffening 2.4 %, 1.1 %).
  The stiffening (the hub's pull, at up to 0.2 of the first bending frequency) moves the
  moment by 1 %, less than the models' other differences:
  the FE driver is a rotational penalty on the face
  director (its stiff oscillator leaves a ripple of a few %, tests/regression/driven_pendulum.py)
  with a Nitsche hinge, the reduced bar an exact constraint on the Craig-Bampton face rotation
  with 4 normal modes (8 modes move the moment by 1.6 %); BDF and HHT give the same 3.1 %."""
import numpy as np
from _harness import run, prm, check_close, check_below, finish

rho, a, L, tau = 7.8e-9, 10.0, 400.0, 0.05
m = rho * a * a * L
I_A = m * (L**2 / 3 + a**2 / 12)


def drive(t):
    x = np.clip(t / tau, 0, 1)
    return x**3 * (10 - 15 * x + 6 * x * x), (60 * x - 180 * x**2 + 120 * x**3) / tau**2


rigid = ['Analysis=Multibody', 'Body BAR/Multibody model=Rigid']
errors = []
for dt in [2.5e-4, 1.25e-4]:
    h = run(prm('pendulum_motion_driver.prm'), f'mb_driver_rigid_{dt}',
            rigid + [f'Time integration/Time step size={dt}'])
    theta_p, acc = drive(h['time'])
    M_exact = I_A * acc
    print(f'rigid bar, HHT, dt = {dt}')
    check_below('max |HINGE_angle - theta_p| (rad)', np.abs(h['HINGE_angle'] - theta_p).max(), 1e-9)
    check_below('hinge gap (mm)', h['HINGE_gap'].max(), 1e-8)
    check_below('|E_total| / max W_ext', np.abs(h['E_total']).max() / h['W_ext'].max(), 1e-4)
    check_below('W_ext after the drive / max W_ext', abs(h['W_ext'][-1]) / h['W_ext'].max(), 1e-4)
    errors.append(np.abs(h['HINGE_drive_moment'] - M_exact).max() / np.abs(M_exact).max())
    check_below('max |drive moment - I_A theta_p\'\'| / peak (HHT, first order)', errors[-1], 8e-2)
check_close('error ratio dt / (dt/2) (first order: 2)', errors[0] / errors[1], 2.0, 0.15)

h = run(prm('pendulum_motion_driver.prm'), 'mb_driver_rigid_bdf',
        rigid + ['Time integration/Scheme=BDF', 'Multibody/Relative tolerance=1e-9',
                 'Multibody/Absolute tolerance=1e-9'])
theta_p, acc = drive(h['time'])
M_exact = I_A * acc
print('rigid bar, BDF')
check_below('max |HINGE_angle - theta_p| (rad)', np.abs(h['HINGE_angle'] - theta_p).max(), 1e-9)
check_below('max |drive moment - I_A theta_p\'\'| / peak',
            np.abs(h['HINGE_drive_moment'] - M_exact).max() / np.abs(M_exact).max(), 1e-4)
check_close('peak drive moment (N mm)', h['HINGE_drive_moment'].max(), M_exact.max(), 1e-5)
check_below('|E_total| / max W_ext', np.abs(h['E_total']).max() / h['W_ext'].max(), 1e-7)

print('reduced bar, HHT, against the FE run')
r = run(prm('pendulum_motion_driver_rom.prm'), 'mb_driver_rom')
fe = run(prm('pendulum_motion_driver.prm'), 'mb_driver_fe')
t = r['time']
theta_p, _ = drive(t)
check_below('max |HINGE_angle - theta_p| (rad)', np.abs(r['HINGE_angle'] - theta_p).max(), 1e-9)
check_below('|E_total| / max W_ext, geometric stiffening', np.abs(r['E_total']).max() / r['W_ext'].max(), 1e-3)
linear = run(prm('pendulum_motion_driver_rom.prm'), 'mb_driver_rom_linear', ['Reduction/Geometric stiffening=false'])
check_below('|E_total| / max W_ext, linear modes', np.abs(linear['E_total']).max() / linear['W_ext'].max(), 1e-3)
check_below('output times match the FE run', np.abs(fe['time'] - t).max(), 1e-12)
during = t <= tau + 1e-9
Mr, Mf = r['HINGE_drive_moment'], fe['HINGE_drive_moment']
peak = np.abs(Mf[during]).max()
check_below('rms (reduced - FE) drive moment over the drive / FE peak',
            np.sqrt(np.mean((Mr - Mf)[during]**2)) / peak, 5e-2)
check_close('peak |drive moment| during the drive (N mm)', np.abs(Mr[during]).max(), peak, 4e-2)
first = t <= 0.5 * tau + 1e-9
check_close('int_0^0.025 M dt (N mm s)', np.trapz(Mr[first], t[first]),
            np.trapz(Mf[first], t[first]), 2e-2)
finish()
