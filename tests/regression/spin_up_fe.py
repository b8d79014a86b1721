"""The FE spin-up of a hinged beam (prm/spin_up.prm, ws = 6 rad/s, full 20 s) on a coarser
mesh and time step (8 Q2 elements along, dt = 0.02 s: ~15 s wall), checked for physics and
against the reference tests/regression/expected/spin_up_fe_w6.csv (16 along, dt =
0.005 s, written by benchmarks/spin_up.py; doc/benchmarks.md, "Spin-up of a hinged beam (FE)"):

- the tip's transverse deflection in the rotating frame, TIP_frame_uy, stays bounded (a
  geometrically linear model would diverge past the first bending frequency 3.80 rad/s) and its
  lag peaks near the reference's -573.05 mm at 6.76 s: the band (1 %, 0.1 s) is ~1.6x the
  coarse setting's discretization error measured against the reference (0.61 %, 0 s);
- the whole TIP_frame_uy history follows the reference within 1.2 % of its peak (measured
  0.61 %);
- energy balance W_ext = E_kin + E_int + E_joint + dissipations within 1 % of max W_ext (HHT
  at alpha = -0.05 dissipates a little, more at dt = 0.02: measured 0.67 %; 0.03 % at 0.005);
- the hub follows theta_p(t): |HUB_angle - theta_p| < 1e-4 rad (measured 2.9e-5), and equals
  the driver's own
  penalty error M/kappa_theta (kappa_theta = gamma E |G| / h * I_zeta, h = L/8, I_zeta = b^2/12);
- after the spin-up the mean axial tip displacement is the centrifugal stretch of a hinged rod,
  u(L) = rho ws^2 L^3 / (3 E) (N(x) = rho A ws^2 (L^2 - x^2)/2, u(L) = int N/(EA) dx), to 1 %."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _harness import SOURCE, check_below, check_close, finish, prm, run  # noqa: E402
from history import read_history  # noqa: E402
from spin_up import LENGTH, YOUNGS_MODULUS, centrifugal_stretch, hub_angle, metrics  # noqa: E402

ws = 6.0
n_along, gamma = 8, 1000.0
h = run(prm('spin_up.prm'), 'spin_up_fe',
        [f'Mesh/Elements along={n_along}', 'Time integration/Time step size=0.02',
         'Output/VTU interval=0', f'Joint HUB/Penalty factor={gamma}'])
reference = read_history(os.path.join(SOURCE, 'tests', 'regression', 'expected', 'spin_up_fe_w6.csv'))
m = metrics(h, ws)
uy_ref = reference['TIP_frame_uy']

check_below('max |TIP_frame_uy| over the run (mm): bounded, < L/10', np.abs(h['TIP_frame_uy']).max(), LENGTH / 10)
check_close('peak lag min TIP_frame_uy (mm)', m['uy_min'], uy_ref.min(), 0.01)
check_below('time of the peak lag vs the reference (s)',
            abs(m['t_min'] - reference['time'][np.argmin(uy_ref)]), 0.1)
ref_on_rows = np.interp(h['time'], reference['time'], uy_ref)
check_below('max |TIP_frame_uy - reference| / max |reference|',
            np.abs(h['TIP_frame_uy'] - ref_on_rows).max() / np.abs(uy_ref).max(), 0.012)
check_below('energy balance |W_ext - (E_kin + E_int + E_joint + E_visc + E_damp)| / max W_ext',
            m['balance'], 0.01)
check_below('max |HUB_angle - theta_p(t)| (rad)', m['angle_error'], 1e-4)
b2 = 77.4597**2
kappa_theta = gamma * YOUNGS_MODULUS * b2 / (LENGTH / n_along) * (b2 / 12)
error = h['HUB_angle'] - hub_angle(h['time'], ws)
predicted = -h['HUB_drive_moment'] / kappa_theta
check_below('HUB_angle - theta_p = -M/kappa_theta (max difference / max |M/kappa_theta|)',
            np.abs(error - predicted).max() / np.abs(predicted).max(), 0.01)
check_close('mean TIP_frame_ux over [Ts, 20 s] vs rho ws^2 L^3/(3E) (mm)', m['ux_mean_after'],
            centrifugal_stretch(ws), 0.01)
finish()
