"""The NaN/Inf guard on every state update (doc/outputs.md): a forced NaN in the state (the
FLEXMBD_TEST_NON_FINITE_AT_TIME hook poisons the first candidate at or after t = 0.01 s) stops
the run with exit 3, a message naming the quantity and the time, status "failed" with that
reason, history.csv ending with the last good state, and a checkpoint of it: `--restart`
without the hook then completes and equals an uninterrupted run. FE HHT, explicit, multibody
HHT."""
import json
import os
import shutil
import subprocess

from _harness import FLEXMBD, prm, finish, check

root = os.path.join(os.getcwd(), 'regression_output', 'non_finite_guard')
shutil.rmtree(root, ignore_errors=True)


def run(input_file, out, sets, poison=None, restart=False):
    cmd = [FLEXMBD, 'run', input_file, '--set', 'Output directory=' + out]
    for s in sets:
        cmd += ['--set', s]
    env = dict(os.environ, OPENBLAS_NUM_THREADS='1')
    if poison is not None:
        env['FLEXMBD_TEST_NON_FINITE_AT_TIME'] = str(poison)
    return subprocess.run(cmd + (['--restart'] if restart else []), capture_output=True, text=True, env=env)


def rows(out):
    return [l for l in open(os.path.join(out, 'history.csv')) if not l.startswith('#')]


cases = [('fe_hht', prm('three_bar.prm'), ['Mesh/Elements along=4', 'Time integration/End time=0.02'], 0.01),
         ('explicit', prm('three_bar_wave.prm'), ['Mesh/Elements along=4', 'Time integration/End time=1e-4'], 5.05e-5),
         ('multibody_hht', prm('three_bar_rom.prm'), ['Mesh/Elements along=4', 'Time integration/End time=0.02',
                                                      'Time integration/Scheme=HHT'], 0.01)]
for label, input_file, sets, t_poison in cases:
    full = os.path.join(root, label + '_full')
    run(input_file, full, sets)
    out = os.path.join(root, label)
    p = run(input_file, out, sets, poison=t_poison)
    message = p.stderr.strip()
    check(f'{label}: exit {p.returncode} (3), the message names the quantity and the time',
          p.returncode == 3 and 'is not finite at DoF' in message and 't = ' in message, message[-400:])
    info = json.load(open(os.path.join(out, 'run_info.json')))
    check(f'{label}: run_info status "{info["status"]}" with the reason',
          info['status'] == 'failed' and 'not finite' in info.get('reason', ''))
    history = rows(out)
    last = float(history[-1].split(',')[0])
    finite = all(float(x) == float(x) and abs(float(x)) != float('inf') for l in history[1:] for x in l.split(','))
    check(f'{label}: history.csv ends with the last good state (t = {last:.6g} s < {t_poison}), all finite',
          finite and 0 < last < t_poison)
    p = run(input_file, out, sets, restart=True)
    check(f'{label}: --restart from the last good state completes', p.returncode == 0, p.stderr[-300:])
    check(f'{label}: and equals the uninterrupted run', rows(out) == rows(full))
finish()
