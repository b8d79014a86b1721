"""Outputs that are never corrupt (doc/outputs.md): the three-bar is killed with SIGKILL at
several moments of a run (0.4, 1.0 and 1.6 s after its first history row, its increments paced
by FLEXMBD_TEST_PAUSE_PER_INCREMENT so that it still steps then); every time, history.csv has only complete rows of numbers,
solution.pvd lists only VTU files that exist and parse whole, run_info.json parses, and
`--restart` from the newest checkpoint (written every 0.3 wall seconds) completes with rows
equal bit for bit to an uninterrupted run's."""
import json
import os
import shutil
import subprocess
import time
import xml.etree.ElementTree as ET

from _harness import FLEXMBD, prm, finish, check

root = os.path.join(os.getcwd(), 'regression_output', 'kill_outputs')
shutil.rmtree(root, ignore_errors=True)
sets = ['Mesh/Elements along=4', 'Time integration/End time=0.15', 'Output/Output interval=2.5e-4',
        'Output/VTU interval=1e-3', 'Output/Checkpoint interval=0.3']
env = dict(os.environ, OPENBLAS_NUM_THREADS='1')


def command(out, restart=False):
    cmd = [FLEXMBD, 'run', prm('three_bar.prm'), '--set', 'Output directory=' + out]
    for s in sets:
        cmd += ['--set', s]
    return cmd + (['--restart'] if restart else [])


def data_rows(out):
    return [l for l in open(os.path.join(out, 'history.csv')) if not l.startswith('#')]


reference = os.path.join(root, 'full')
start = time.time()
subprocess.run(command(reference), env=env, capture_output=True, check=True)
duration = time.time() - start
expected = data_rows(reference)
print(f'  the uninterrupted run takes {duration:.2f} s')

# Killed 0.4, 1.0 and 1.6 s after its first history row. Each increment of the killed runs waits
# 5 ms (the FLEXMBD_TEST_PAUSE_PER_INCREMENT hook, which changes no result), so that they still
# step then, at any speed of the machine (600 increments: at least 3 s).
paced = dict(env, FLEXMBD_TEST_PAUSE_PER_INCREMENT='0.005')
for delay in (0.4, 1.0, 1.6):
    out = os.path.join(root, f'killed_{delay}')
    p = subprocess.Popen(command(out), env=paced, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    history = os.path.join(out, 'history.csv')
    while p.poll() is None and not (os.path.exists(history) and len(data_rows(out)) > 1):
        time.sleep(0.02)
    time.sleep(delay)
    if p.poll() is not None:
        check(f'the run still stepped {delay} s after its first row', False)
        continue
    p.kill()
    p.wait()
    rows = data_rows(out)
    n = len(rows[0].split(','))
    whole = all(l.endswith('\n') and len(l.split(',')) == n and
                all(x == x for x in map(float, l.split(','))) for l in rows[1:])
    check(f'killed after {delay} s: history.csv has {len(rows) - 1} complete rows', whole and len(rows) > 1)
    pvd = os.path.join(out, 'solution.pvd')
    listed = [d.get('file') for d in ET.parse(pvd).getroot().iter('DataSet')] if os.path.exists(pvd) else []
    readable = all(ET.parse(os.path.join(out, f)).getroot().tag == 'VTKFile' for f in listed)
    check(f'killed after {delay} s: solution.pvd lists {len(listed)} frames, each a whole VTU file', readable)
    info = json.load(open(os.path.join(out, 'run_info.json')))
    check(f'killed after {delay} s: run_info.json parses, status "{info["status"]}"', info['status'] == 'running')
    if os.path.isdir(os.path.join(out, 'checkpoints')):
        r = subprocess.run(command(out, restart=True), env=env, capture_output=True, text=True)
        check(f'killed after {delay} s: --restart completes', r.returncode == 0, r.stderr[-300:])
        check(f'killed after {delay} s: restarted rows equal the uninterrupted run', data_rows(out) == expected)
    else:
        print(f'  note  killed after {delay} s: no checkpoint yet')
finish()
