"""Rigid bodies in the transient FE analysis (Body NAME/Model = Rigid, doc/theory.md Sec. 3.1):
a rigid body's nodes follow four of them, so its mass and inertia are its mesh's.

 - The driven pendulum of prm/pendulum.prm with a rigid bar: its rotation follows the
   closed-form rigid pendulum theta(t) = (M0 / I_A) int int S, I_A = m (L^2/3 + a^2/12), to
   2e-4 through about 70 degrees (the FE bar needs E x 1000 for 1e-3), and W_ext equals the
   rigid kinetic energy I_A omega^2 / 2 to 1e-4.
 - The three-bar with all three bars rigid (8 Q2 along, dt = 5e-4 s) against the rigid
   linkage of doc/three_bar.md Sec. 1.7 (the Multibody analysis' rigid bodies with Lagrange
   multipliers, an independent method): the crank angle at 0.10, 0.15 and 0.25 s within 0.1
   degree of 137.6, 199.5 and 332.0, the kinetic energy after the moment stops within 2e-4 of
   18569 mJ, the joint gaps below 1e-4 mm, the energy balance |E_total| / W_ext < 1e-4.
 - prm/three_bar_rigid_crank.prm's model (P rigid, Q and L FE) at 8 Q2 along against the
   all-FE run whose P is 1000x stiffer: the crank angle within 0.05 degree over the 0.25 s,
   the chord deflections of Q and L within 1 % of their peak.
 - The corotated preconditioner (the example's) against the kept tangent: the crank angles
   within 1e-4 degree, fewer GMRES iterations.
 - With Newmark (gamma = 1/2, beta = 1/4) the same hybrid model keeps the energy balance
   |E_total - 0| <= 1e-4 W_ext through 0.25 s.
 - Two MPI ranks give the one-rank history to the Newton tolerance (the GMRES iterations
   and renewals may differ by one or two): every column within 2e-5 of the scale of its
   quantity (measured 4e-6, a joint force), and the rigid crank's midpoint on its chord.
 - Interrupted after increment 60 and restarted, the run's history equals the uninterrupted
   run's bit for bit.
 - Inputs a rigid body refuses, each with exit 2 and a message naming the entry."""
import json
import os
import subprocess

import numpy as np

from _harness import (FLEXMBD, check, check_below, check_close, finish,
                      history_rows, prm, run)

from _pendulum import I_A, L, omega_end, theta_exact  # noqa: E402


h = run(prm('pendulum.prm'), 'rigid_pendulum', ['Body BAR/Model=Rigid'])
t = h['time']
theta = np.unwrap(np.arctan2(h['TIP_uy'], L + h['TIP_ux']))
for tt in [0.02, 0.035, 0.05]:
    i = int(np.argmin(abs(t - tt)))
    check_close(f'rigid pendulum: rotation at t = {t[i]:.3f} s (rad)', theta[i], theta_exact(t[i]), 2e-4)
check_close('rigid pendulum: W_ext vs I_A omega^2 / 2', h['W_ext'][-1],
            0.5 * I_A * omega_end(t[-1])**2, 1e-4)
check_below('rigid pendulum: hinge gap / L', h['HINGE_gap'].max() / L, 1e-6)

# All three bars rigid against the rigid linkage.
coarse = ['Mesh/Elements along=8', 'Output/VTU interval=0']
all_rigid = [f'Body {b}/Model=Rigid' for b in 'PQL'] + ['Stations=']
h = run(prm('three_bar_rigid_crank.prm'), 'rigid_three_bar',
        coarse + all_rigid + ['Time integration/Time step size=5e-4'])
t = h['time']
crank = np.degrees(np.unwrap(np.arctan2(400 + h['B_uy'], h['B_ux'])))
for tt, ref in [(0.10, 137.6), (0.15, 199.5), (0.25, 332.0)]:
    i = int(np.argmin(abs(t - tt)))
    check_below(f'three rigid bars: |crank({tt}) - {ref}| (deg)', abs(crank[i] - ref), 0.1)
late = t > 0.11
check_close('three rigid bars: kinetic energy after 0.11 s (mJ), rigid linkage 18569',
            h['E_kin'][late].mean(), 18569.0, 2e-4)
check_below('three rigid bars: joint gaps (mm)', max(h[j + '_gap'].max() for j in 'ABCD'), 1e-4)
check_below('three rigid bars: max |E_total| / max W_ext', abs(h['E_total']).max() / h['W_ext'].max(), 1e-4)

# P rigid, Q and L FE, against the all-FE run with a 1000x stiffer P.
hybrid = run(prm('three_bar_rigid_crank.prm'), 'rigid_crank', coarse)
stiff = run(prm('three_bar_rigid_crank.prm'), 'rigid_crank_stiff_fe',
            coarse + ['Body P/Model=Finite elements', "Body P/Young's modulus=7e7"])


def crank_angle(h):
    return np.degrees(np.unwrap(np.arctan2(400 + h['B_uy'], h['B_ux'])))


check_below('P rigid vs P 1000x stiffer FE: max |crank angle difference| (deg)',
            abs(crank_angle(hybrid) - crank_angle(stiff)).max(), 0.05)
for probe in ('Q1', 'L1'):
    c = probe + '_defl'
    check_below(f'P rigid vs P 1000x stiffer FE: max |{c} difference| / peak',
                abs(hybrid[c] - stiff[c]).max() / abs(stiff[c]).max(), 1e-2)

# The corotated preconditioner (the example's) turns the rigid crank's masters with it: the
# same history as with the kept tangent, to the Newton tolerance, in fewer GMRES iterations.
kept = run(prm('three_bar_rigid_crank.prm'), 'rigid_crank_kept',
           coarse + ['Newton/Krylov preconditioner=Kept tangent'])
check_below('corotated vs kept tangent: max |crank angle difference| (deg)',
            abs(crank_angle(hybrid) - crank_angle(kept)).max(), 1e-4)


def gmres_iterations(name):
    info = os.path.join(os.getcwd(), 'regression_output', name, 'run_info.json')
    return json.load(open(info))['krylov_iterations']


corotated_its, kept_its = gmres_iterations('rigid_crank'), gmres_iterations('rigid_crank_kept')
check(f'corotated: fewer GMRES iterations than the kept tangent ({corotated_its} < {kept_its})',
      corotated_its < kept_its)

h = run(prm('three_bar_rigid_crank.prm'), 'rigid_crank_newmark',
        coarse + ['Time integration/Scheme=Newmark', 'Time integration/Newmark beta=0.25',
                  'Time integration/Newmark gamma=0.5'])
check_below('P rigid, Newmark: max |E_total| / max W_ext', abs(h['E_total']).max() / h['W_ext'].max(), 1e-4)

# Two ranks.
short = coarse + ['Time integration/End time=0.03']
one = run(prm('three_bar_rigid_crank.prm'), 'rigid_crank_one_rank', short)
two = run(prm('three_bar_rigid_crank.prm'), 'rigid_crank_two_ranks', short, ranks=2)
# Each column against the scale of its quantity: the largest |value| of the columns of that
# unit (lengths, velocities, forces, angles, stresses, moments with the applied 2e4 N mm,
# energies), as tests/regression/mpi_three_bar.py does; the out-of-plane columns are
# round-off of that scale.
families = {'length': ('_ux', '_uy', '_uz', '_defl', '_gap'), 'velocity': ('_vx', '_vy', '_vz'),
            'force': ('_Fx', '_Fy', '_Fz'), 'angle': ('_angle', '_tilt'), 'stress': ('_vm',),
            'moment': ('_Mtilt', '_drive_moment')}


def family(c):
    if c == 'W_ext' or c.startswith('E_'):
        return 'energy'
    return next(f for f, ends in families.items() if c.endswith(ends))


scale = {'moment': 2e4}
for c in one:
    if c != 'time':
        scale[family(c)] = max(scale.get(family(c), 0.0), abs(one[c]).max())
worst, column = max((abs(one[c] - two[c]).max() / scale[family(c)], c) for c in one if c != 'time')
check_below('the rigid crank: its midpoint stays on the chord AB, max |P1_defl| (mm)',
            max(abs(one['P1_defl']).max(), abs(two['P1_defl']).max()), 1e-9)
check_below(f'2 ranks vs 1: largest difference / the scale of its quantity ({column})', worst, 2e-5)

# Interrupted and restarted.
out = os.path.join(os.getcwd(), 'regression_output', 'rigid_crank_cut')
cmd = [FLEXMBD, 'run', prm('three_bar_rigid_crank.prm'), '--set', 'Output directory=' + out]
for s in short:
    cmd += ['--set', s]
env = dict(os.environ, OPENBLAS_NUM_THREADS='1', FLEXMBD_TEST_SIGNAL_AT_INCREMENT='60')
p = subprocess.run(cmd, capture_output=True, text=True, env=env)
check('interrupted after increment 60: exit 143', p.returncode == 143, p.stderr.strip()[-300:])
env.pop('FLEXMBD_TEST_SIGNAL_AT_INCREMENT')
p = subprocess.run(cmd + ['--restart'], capture_output=True, text=True, env=env)
check('restarted: exit 0', p.returncode == 0, p.stderr.strip()[-300:])
reference = os.path.join(os.getcwd(), 'regression_output', 'rigid_crank_one_rank')
check('restarted history equals the uninterrupted one bit for bit',
      history_rows(out) == history_rows(reference))

# What a rigid body refuses: exit 2 and the entry at fault.
refused = os.path.join(os.getcwd(), 'regression_output', 'rigid_refused')
base = os.path.join(prm('three_bar_rigid_crank.prm'))
for label, input_file, sets, words in (
        ('central differences', base, ['Time integration/Scheme=Central difference'],
         ['Body P/Model', 'implicit schemes']),
        ('a station in the rigid body', base, ['Stations=P1', 'Station P1/Point=0, 200, 0'],
         ['Station P1/Point', 'rigid body']),
        ('a Nitsche joint on it', base, ['Joint A/Enforcement=Nitsche'],
         ['Joint A', 'Enforcement', 'Penalty']),
        ('a frequency analysis', base, ['Analysis=Frequency'], ['Body P/Model', 'Transient']),
        ('a clamped rigid body', prm('cantilever_dynamic.prm'), ['Body BAR/Model=Rigid'],
         ['cantilever_dynamic.prm', 'Boundary condition CLAMP/Face', 'rigid body BAR', 'joint']),
        ('a stiffness factor below 1', base, ['Body P/Rigid stiffness factor=0.5'],
         ['Body P/Rigid stiffness factor'])):
    cmd = [FLEXMBD, 'run', input_file, '--set', 'Output directory=' + refused,
           '--set', 'Time integration/End time=5e-4']
    for s in sets:
        cmd += ['--set', s]
    p = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ, OPENBLAS_NUM_THREADS='1'))
    message = p.stderr.strip()
    check(f'refused, {label}: exit 2 with the entry', p.returncode == 2 and
          all(w in message for w in words) and 'Aborted' not in message, message[-300:])
finish()
