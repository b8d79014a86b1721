"""Shared helpers for regression tests: run flexmbd on an input with overrides, read its
history, and check numbers, printing every compared quantity."""
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), '..', '..', 'scripts'))
from history import read_history  # noqa: E402

FLEXMBD = sys.argv[1]
SOURCE = sys.argv[2]
failures = []


def prm(name):
    return os.path.join(SOURCE, 'prm', name)


# Open MPI refuses to start as root (as CI runs) unless these are set.
MPI_ENVIRONMENT = {'OMPI_ALLOW_RUN_AS_ROOT': '1', 'OMPI_ALLOW_RUN_AS_ROOT_CONFIRM': '1'}


def mpi_prefix(ranks):
    """The command words that start a program on RANKS MPI ranks, to put before it:
    mpiexec -n RANKS --oversubscribe (FLEXMBD_MPIEXEC names another launcher). Run it with
    MPI_ENVIRONMENT added to the environment."""
    launcher = (os.environ.get('FLEXMBD_MPIEXEC') or shutil.which('mpiexec')
                or shutil.which('mpirun'))
    if not launcher:
        raise SystemExit('no MPI launcher (mpiexec) found; set FLEXMBD_MPIEXEC')
    return [launcher, '-n', str(ranks), '--oversubscribe']


def run(input_file, output_dir, sets=(), with_output=False, ranks=1):
    """Run a model into regression_output/OUTPUT_DIR (under the working directory, build/tests
    under ctest), on RANKS MPI ranks if more than one; return its history columns (and its
    screen output if asked)."""
    output_dir = os.path.join(os.getcwd(), 'regression_output', output_dir)
    cmd = [FLEXMBD, 'run', input_file, '--set', 'Output directory=' + output_dir]
    for s in sets:
        cmd += ['--set', s]
    env = dict(os.environ, OPENBLAS_NUM_THREADS='1')
    if ranks > 1:
        cmd = mpi_prefix(ranks) + cmd
        env.update(MPI_ENVIRONMENT)
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if p.returncode != 0:
        print(p.stdout[-3000:], p.stderr[-3000:])
        raise SystemExit('flexmbd failed: ' + ' '.join(cmd))
    path = os.path.join(output_dir, 'history.csv')
    # Frequency analyses and reductions write no history.
    history = read_history(path) if os.path.exists(path) else None
    return (history, p.stdout) if with_output else history


def check_below(what, value, bound):
    ok = value <= bound
    print(('  ok    ' if ok else '  FAIL  ') + f'{what}: {value:.6g} (bound {bound:.3g})')
    if not ok:
        failures.append(what)


def check_close(what, value, expected, rel):
    err = abs(value - expected) / abs(expected)
    ok = err <= rel
    print(('  ok    ' if ok else '  FAIL  ') +
          f'{what}: {value:.8g} (expected {expected:.8g}, rel. error {err:.3g}, tolerance {rel:.3g})')
    if not ok:
        failures.append(what)


def finish():
    print('all checks passed' if not failures else 'FAILED: ' + ', '.join(failures))
    sys.exit(1 if failures else 0)
