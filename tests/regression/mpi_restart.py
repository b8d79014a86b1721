"""Checkpoint and restart on 2 MPI ranks (doc/outputs.md), and the inputs a distributed run
refuses:

 - the three-bar (HHT, 4 elements per bar, to 0.02 s) on 2 ranks interrupted by SIGTERM after
   increment 37 (the FLEXMBD_TEST_SIGNAL_AT_INCREMENT hook, which every rank gets from the
   launcher's environment) exits 143 with status "interrupted"; `--restart` on 2 ranks
   continues it, and its history.csv rows, solution.pvd, .pvtu records and per-rank .vtu
   pieces equal those of the uninterrupted 2-rank run bit for bit;
 - the same for explicit central differences (prm/three_bar_wave.prm, 2e-4 s, the stable
   increment refreshed every 50 increments) interrupted by SIGINT after increment 120 (130);
 - a real SIGTERM sent to the launcher (mpiexec forwards it to the ranks) while the HHT run is
   under way (each increment paced by FLEXMBD_TEST_PAUSE_PER_INCREMENT, so that it still steps
   when the signal arrives): status "interrupted" with the message, and the restart again equals the
   uninterrupted run. The exit code is the launcher's: Open MPI's mpiexec, itself signalled,
   exits 1 whatever its ranks return (the hook's signal, which the ranks get directly, gives
   their 143 through MPI_Abort); only a non-zero code is asserted;
 - the 2-rank checkpoint restarted on 1 rank, and a 1-rank checkpoint on 2 ranks: exit 2, with
   a message that names the ranks (the DoF numbering depends on the partition), and the
   output folder left as it was (history.csv, solution.pvd, run_info.json unchanged);
 - bad input on 2 ranks, each exit 2 with its message within 120 s (no rank left waiting):
   Analysis = Frequency, Reduction and Multibody (serial analyses), and a Nitsche joint with
   central differences (refused on any number of ranks: found by every rank)."""
import json
import os
import shutil
import signal
import subprocess
import time

from _harness import (FLEXMBD, MPI_ENVIRONMENT, check, finish, history_rows, mpi_prefix, prm,
                      vtu_text)

root = os.path.join(os.getcwd(), 'regression_output', 'mpi_restart')
shutil.rmtree(root, ignore_errors=True)


def command(input_file, out, sets, ranks, restart):
    cmd = [FLEXMBD, 'run', input_file, '--set', 'Output directory=' + out]
    for s in sets:
        cmd += ['--set', s]
    if restart:
        cmd.append('--restart')
    env = dict(os.environ, OPENBLAS_NUM_THREADS='1')
    env.pop('FLEXMBD_TEST_SIGNAL_AT_INCREMENT', None)
    env.pop('FLEXMBD_TEST_PAUSE_PER_INCREMENT', None)
    if ranks > 1:
        cmd = mpi_prefix(ranks) + cmd
        env.update(MPI_ENVIRONMENT)
    return cmd, env


def run(input_file, name, sets, ranks=2, hook=None, restart=False, timeout=300):
    out = os.path.join(root, name)
    cmd, env = command(input_file, out, sets, ranks, restart)
    if hook:
        env['FLEXMBD_TEST_SIGNAL_AT_INCREMENT'] = hook
    t0 = time.time()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=timeout)
    except subprocess.TimeoutExpired as e:
        p = subprocess.CompletedProcess(cmd, 'timeout', e.stdout or '', f'timed out after {timeout} s')
    print(f'  ({name}{" --restart" if restart else ""} on {ranks} rank(s): exit {p.returncode}, '
          f'{time.time() - t0:.1f} s)')
    return p, out


def same_outputs(label, reference, restarted):
    a, b = history_rows(reference), history_rows(restarted)
    first = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), None)
    check(f'{label}: history.csv rows equal bit for bit ({len(a) - 1} rows)', a == b,
          f'{len(a)} / {len(b)} rows, first difference at row {first}')
    frames = sorted(os.listdir(os.path.join(reference, 'solution')))
    equal = vtu_text(os.path.join(reference, 'solution.pvd')) == \
        vtu_text(os.path.join(restarted, 'solution.pvd')) and all(
            vtu_text(os.path.join(reference, 'solution', f)) ==
            vtu_text(os.path.join(restarted, 'solution', f)) for f in frames)
    n_pvtu = sum(f.endswith('.pvtu') for f in frames)
    check(f'{label}: solution.pvd, its {n_pvtu} .pvtu and {len(frames) - n_pvtu} .vtu pieces equal',
          equal and n_pvtu > 0)


def interrupted(label, p, out, code):
    """Exit @p code (None: any but 0), status "interrupted", the message."""
    info = json.load(open(os.path.join(out, 'run_info.json')))
    check(f'{label}: exit {p.returncode} (expected {code or "non-zero"}), status "{info["status"]}", '
          'the message says --restart',
          (p.returncode == code if code else p.returncode not in (0, 'timeout')) and
          info['status'] == 'interrupted' and '--restart' in p.stderr and
          'interrupted by SIG' in str(info.get('reason')),
          p.stderr.strip()[-400:])
    print(f'    {info.get("reason", "")}')


def restarted(label, input_file, sets, out, reference):
    p, _ = run(input_file, os.path.basename(out), sets, restart=True)
    check(f'{label}: the restarted 2-rank run completes', p.returncode == 0 and 'restarted at t' in p.stdout,
          p.stderr[-400:])
    info = json.load(open(os.path.join(out, 'run_info.json')))
    check(f'{label}: run_info "completed", restarted_from set, mpi_ranks 2',
          info['status'] == 'completed' and 'restarted_from' in info and info.get('mpi_ranks') == 2)
    same_outputs(label, reference, out)


def equality(label, input_file, sets, hook, code):
    full, ref = run(input_file, label + '_full', sets)
    check(f'{label}: uninterrupted 2-rank run', full.returncode == 0, full.stderr[-400:])
    p, out = run(input_file, label + '_cut', sets, hook=hook)
    interrupted(label, p, out, code)
    shutil.copytree(out, out + '_copy')  # for the restart on another number of ranks
    restarted(label, input_file, sets, out, ref)
    return ref, out + '_copy'


three_bar = prm('three_bar.prm')
coarse = ['Mesh/Elements along=4', 'Time integration/End time=0.02', 'Output/VTU interval=0.005']
ref, cut_copy = equality('hht', three_bar, coarse, '37', 143)
equality('explicit', prm('three_bar_wave.prm'),
         ['Mesh/Elements along=4', 'Time integration/End time=2e-4', 'Explicit/Refresh interval=50',
          'Output/VTU interval=5e-5'], '120:INT', 130)

# A real SIGTERM to the launcher, once the run has written some history. mpiexec passes it to
# the ranks about a second later, and the 400 increments may take less than that on a fast day:
# each increment of the signalled run waits 20 ms (the FLEXMBD_TEST_PAUSE_PER_INCREMENT hook,
# which changes no result), so the signal comes while it steps on a machine of any speed.
longer = ['Mesh/Elements along=4', 'Time integration/End time=0.1', 'Output/VTU interval=0.025']
full, ref_long = run(three_bar, 'hht_long_full', longer)
check('hht to 0.1 s: uninterrupted 2-rank run', full.returncode == 0, full.stderr[-400:])
out = os.path.join(root, 'hht_long_signal')
cmd, env = command(three_bar, out, longer, 2, False)
env['FLEXMBD_TEST_PAUSE_PER_INCREMENT'] = '0.02'
t0 = time.time()
proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
history = os.path.join(out, 'history.csv')
while proc.poll() is None and time.time() - t0 < 120:
    if os.path.exists(history) and len(history_rows(out)) > 5:  # 5 of 100 output rows: 0.005 s
        break
    time.sleep(0.05)
sent_at = len(history_rows(out)) - 1 if os.path.exists(history) else 0
proc.send_signal(signal.SIGTERM)
try:
    stdout, stderr = proc.communicate(timeout=120)
except subprocess.TimeoutExpired:
    proc.kill()
    stdout, stderr = proc.communicate()
p = subprocess.CompletedProcess(cmd, proc.returncode, stdout, stderr)
print(f'  (SIGTERM to {os.path.basename(cmd[0])} after {sent_at} history rows, '
      f'{time.time() - t0:.1f} s: exit {p.returncode})')
interrupted('hht, SIGTERM to the launcher', p, out, None)
restarted('hht, SIGTERM to the launcher', three_bar, longer, out, ref_long)

# Another number of ranks: refused, by name, before the outputs are touched.
def outputs(folder):
    return [open(os.path.join(folder, f), 'rb').read() for f in ('history.csv', 'solution.pvd', 'run_info.json')]


def refused_restart(label, name, ranks, written):
    folder = os.path.join(root, name)
    before = outputs(folder)
    p, _ = run(three_bar, name, coarse, ranks=ranks, restart=True)
    check(f'{label}: exit 2, the message names the ranks',
          p.returncode == 2 and f'written by a run on {written} MPI ranks' in p.stderr and
          f'this run has {ranks}' in p.stderr, p.stderr.strip()[-400:])
    check(f'{label}: history.csv, solution.pvd, run_info.json unchanged', outputs(folder) == before)


refused_restart('the 2-rank checkpoint restarted on 1 rank', os.path.basename(cut_copy), 1, 2)
p, out = run(three_bar, 'hht_one_rank_cut', coarse, ranks=1, hook='37')
check('a 1-rank run interrupted (143)', p.returncode == 143, p.stderr.strip()[-300:])
refused_restart('the 1-rank checkpoint restarted on 2 ranks', 'hht_one_rank_cut', 2, 1)

# What a distributed run refuses: exit 2 and the message, on every rank, without a hang.
for label, sets, words in (
        ('a Nitsche joint with central differences',
         ['Joint A/Enforcement=Nitsche', 'Time integration/Scheme=Central difference'],
         ['Joint A/Enforcement', 'Nitsche', 'Enforcement = Penalty']),
        ('Analysis = Frequency', ['Analysis=Frequency'], ['Analysis', 'Frequency', 'one MPI rank']),
        ('Analysis = Reduction', ['Analysis=Reduction'], ['Analysis', 'Reduction', 'one MPI rank']),
        ('Analysis = Multibody', ['Analysis=Multibody'], ['Analysis', 'Multibody', 'one MPI rank'])):
    p, _ = run(three_bar, 'refused', coarse + sets, timeout=120)
    message = [l for l in p.stderr.splitlines() if l.startswith('flexmbd:')]
    check(f'2 ranks, {label}: exit 2 with the message', p.returncode == 2 and
          all(any(w in l for l in message) for w in words), (message[:1] or [p.stderr.strip()[-400:]])[0])
finish()
