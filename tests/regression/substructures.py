"""Substructures in the transient FE analysis (Body NAME/Model = Substructure, doc/theory.md
Sec. 3.2): Craig-Bampton bodies in a floating frame beside full nonlinear FE bodies, with the
same joints.

 - prm/three_bar_hybrid.prm's model (P full FE, Q and L substructures with 4 normal modes, the
   faces of their joints as interfaces) at 16 Q2 along, HHT, against the all-FE run on the same
   mesh: the crank angle within 0.02 degree at 0.25 s, P1's chord deflection within 1 % (RMS
   over the peak), the peak von Mises at P1, P2, P3 within 1 %, and the kinetic energy after
   the moment within 2e-4.
 - With Newmark (gamma = 1/2, beta = 1/4) the hybrid keeps its energy balance
   |E_total| <= 1e-4 W_ext through 0.25 s.
 - Static load stepping: a cantilever substructure held by a Fixed joint gives the FE bar's
   tip deflection (1e-3) and strain energy (2e-3) under a small tip load.
 - A substructure's reduced model read back from the BODY.rom.h5 the run wrote gives the same
   history as the one reduced in the run, bit for bit.
 - Interrupted after increment 60 and restarted, the run's history equals the uninterrupted
   run's bit for bit.
 - Inputs a substructure refuses, each with exit 2 and a message naming the entry (also with
   --dry-run): the explicit scheme, a Nitsche joint on its face, another analysis, another
   body's or another mesh's reduced-model file, a boundary condition on its face, two MPI
   ranks."""
import os
import shutil
import subprocess

import numpy as np

from _harness import (FLEXMBD, MPI_ENVIRONMENT, check, check_below, check_close, finish,
                      history_rows, mpi_prefix, prm, run)

coarse = ['Mesh/Elements along=16', 'Output/VTU interval=0']
hybrid = run(prm('three_bar_hybrid.prm'), 'hybrid', coarse)
fe = run(prm('three_bar_hybrid.prm'), 'hybrid_all_fe',
         coarse + [f'Body {b}/Model=Finite elements' for b in 'QL'])


def crank_angle(h):
    return np.degrees(np.unwrap(np.arctan2(400 + h['B_uy'], h['B_ux'])))


check_below('hybrid vs all FE: |crank angle difference| at 0.25 s (deg)',
            abs(crank_angle(hybrid)[-1] - crank_angle(fe)[-1]), 0.02)
rms = np.sqrt(np.mean((hybrid['P1_defl'] - fe['P1_defl'])**2))
check_below('hybrid vs all FE: P1 chord deflection, RMS difference / peak',
            rms / abs(fe['P1_defl']).max(), 1e-2)
for s in ('P1', 'P2', 'P3'):
    c = s + '_vm'
    check_close(f'hybrid vs all FE: peak von Mises at {s} (MPa)', hybrid[c].max(), fe[c].max(), 1e-2)
late = hybrid['time'] > 0.11
check_close('hybrid vs all FE: kinetic energy after the moment (mJ)',
            hybrid['E_kin'][late].mean(), fe['E_kin'][late].mean(), 2e-4)

h = run(prm('three_bar_hybrid.prm'), 'hybrid_newmark',
        coarse + ['Time integration/Scheme=Newmark', 'Time integration/Newmark beta=0.25',
                  'Time integration/Newmark gamma=0.5'])
check_below('hybrid, Newmark: max |E_total| / max W_ext', abs(h['E_total']).max() / h['W_ext'].max(), 1e-4)

# Static load stepping: a cantilever (prm/elastica_static.prm held by a Fixed joint instead of
# its clamp, the tip load 1e-3 of it: the linear regime, where Craig-Bampton's constraint
# modes make the response to interface loads that of the FE bar).
cantilever = ['Boundary conditions=', 'Joints=ROOT', 'Joint ROOT/Type=Fixed', 'Joint ROOT/Face=BAR_LEFT',
              'Joint ROOT/Penalty factor=100', 'Load TIP/Vector=0, -1.1666666666666667e-3, 0']
fe_static = run(prm('elastica_static.prm'), 'cantilever_static_fe', cantilever)
sub_static = run(prm('elastica_static.prm'), 'cantilever_static_substructure',
                 cantilever + ['Body BAR/Model=Substructure'])
check_close('static cantilever: substructure tip deflection vs FE (mm)',
            sub_static['TIP_uy'][-1], fe_static['TIP_uy'][-1], 1e-3)
check_close('static cantilever: substructure strain energy vs FE (mJ)',
            sub_static['E_int'][-1], fe_static['E_int'][-1], 2e-3)

# The reduced models the run wrote, read back.
short = coarse + ['Time integration/End time=0.03']
reduced = run(prm('three_bar_hybrid.prm'), 'hybrid_short', short)
files = os.path.join(os.getcwd(), 'regression_output', 'hybrid_files')
os.makedirs(files, exist_ok=True)
for b in 'QL':
    shutil.copy(os.path.join(os.getcwd(), 'regression_output', 'hybrid_short', b + '.rom.h5'),
                os.path.join(files, b + '.rom.h5'))
read = run(prm('three_bar_hybrid.prm'), 'hybrid_read', short +
           [f'Body {b}/Reduced model file=' + os.path.join(files, b + '.rom.h5') for b in 'QL'])
check('the reduced-model files read back: the same history bit for bit',
      history_rows(os.path.join(os.getcwd(), 'regression_output', 'hybrid_short')) ==
      history_rows(os.path.join(os.getcwd(), 'regression_output', 'hybrid_read')))

# Interrupted and restarted.
out = os.path.join(os.getcwd(), 'regression_output', 'hybrid_cut')
cmd = [FLEXMBD, 'run', prm('three_bar_hybrid.prm'), '--set', 'Output directory=' + out]
for s in short:
    cmd += ['--set', s]
env = dict(os.environ, OPENBLAS_NUM_THREADS='1', FLEXMBD_TEST_SIGNAL_AT_INCREMENT='60')
p = subprocess.run(cmd, capture_output=True, text=True, env=env)
check('interrupted after increment 60: exit 143', p.returncode == 143, p.stderr.strip()[-300:])
env.pop('FLEXMBD_TEST_SIGNAL_AT_INCREMENT')
p = subprocess.run(cmd + ['--restart'], capture_output=True, text=True, env=env)
check('restarted: exit 0', p.returncode == 0, p.stderr.strip()[-300:])
check('restarted history equals the uninterrupted one bit for bit',
      history_rows(out) == history_rows(os.path.join(os.getcwd(), 'regression_output', 'hybrid_short')))

# What a substructure refuses: exit 2 and the entry at fault, with and without --dry-run.
refused = os.path.join(os.getcwd(), 'regression_output', 'hybrid_refused')
base = prm('three_bar_hybrid.prm')
wrong_file = os.path.join(files, 'Q.rom.h5')
run(prm('three_bar_hybrid.prm'), 'hybrid_other_mesh',
    ['Mesh/Elements along=8', 'Time integration/End time=5e-4', 'Output/VTU interval=0'])
other_mesh = os.path.join(os.getcwd(), 'regression_output', 'hybrid_other_mesh', 'Q.rom.h5')
for label, input_file, sets, words in (
        ('central differences', base, ['Time integration/Scheme=Central difference'],
         ['Body Q/Model', 'implicit schemes']),
        ('a Nitsche joint on it', base, ['Joint C/Enforcement=Nitsche'],
         ['Joint C/Enforcement', 'Penalty']),
        ('a frequency analysis', base, ['Analysis=Frequency'], ['Body Q/Model', 'Transient']),
        ("another body's reduced model", base, ['Body L/Reduced model file=' + wrong_file],
         ['Body L/Reduced model file']),
        ('a reduced model of another mesh', base, ['Body Q/Reduced model file=' + other_mesh],
         ['Body Q/Reduced model file', other_mesh]),
        ('a joint between a rigid body and a substructure', base, ['Body P/Model=Rigid', 'Stations='],
         ['three_bar_hybrid.prm: Joint B', 'rigid body and a substructure']),
        ('a clamped substructure', prm('cantilever_dynamic.prm'), ['Body BAR/Model=Substructure'],
         ['cantilever_dynamic.prm', 'Boundary condition CLAMP/Face', 'substructure BAR', 'joint'])):
    for dry in ([], ['--dry-run']):
        cmd = [FLEXMBD, 'run', input_file, '--set', 'Output directory=' + refused,
               '--set', 'Time integration/End time=5e-4'] + dry
        for s in sets:
            cmd += ['--set', s]
        p = subprocess.run(cmd, capture_output=True, text=True,
                           env=dict(os.environ, OPENBLAS_NUM_THREADS='1'))
        message = p.stderr.strip()
        check(f'refused, {label}{" (dry run)" if dry else ""}: exit 2 with the entry',
              p.returncode == 2 and all(w in message for w in words) and 'Aborted' not in message,
              message[-300:])

# Two ranks: refused so far (the modes are fields of the serial mesh), with the entry.
cmd = mpi_prefix(2) + [FLEXMBD, 'run', base, '--set', 'Output directory=' + refused, '--dry-run']
p = subprocess.run(cmd, capture_output=True, text=True,
                   env=dict(os.environ, OPENBLAS_NUM_THREADS='1', **MPI_ENVIRONMENT))
check('refused, two MPI ranks (dry run): exit 2 with the entry',
      p.returncode == 2 and 'Body Q/Model' in p.stderr and 'one MPI rank' in p.stderr,
      p.stderr.strip()[-300:])
finish()
