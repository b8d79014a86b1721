"""Benchmark (not a test): strong scaling of the FE three-bar on 1 and 2 MPI ranks (issue 13),
refined across the section so that each rank has enough work:

  implicit   prm/three_bar.prm, HHT, 32 Q2 along, 4 x 4 across (47,385 DoFs), MUMPS
  klu        the same with KLU, a few increments: KLU gathers the matrix to one rank
  explicit4  prm/three_bar_explicit.prm, central differences, 32 Q2 along, 4 x 4 across
  explicit8  the same, 8 x 8 across (169,065 DoFs)
  free4      explicit4 without joints and drive (not run unless named in --cases): the cost of
             the couplings, which every rank evaluates whole

Each case runs on 1 rank with 1 thread, on 2 ranks with 1 thread each (mpiexec -n 2 --bind-to
none --mca mpi_yield_when_idle 1), and, for reference, on 1 rank with 2 threads (deal.II's task
threads in the assembly and the explicit sweep; DEAL_II_NUM_THREADS sets them,
OPENBLAS_NUM_THREADS = OMP_NUM_THREADS = 1 always), REPETITIONS times, the repetitions
interleaved so that a change of the machine's load hits every configuration alike; the tables
keep the fastest repetition and give the CPU that other jobs used during it (in cores). The split of the wall time comes from run_info.json:

  implicit: assembly (run_info's assembly_seconds, which includes the ghost exchanges and the
    compress of the assembled forces and matrix), solver (factorization + solve; MUMPS's own
    messages are inside it), communication (rank_communication_seconds, max and min over the
    ranks: exchange, compress and reductions, the wait for the slower rank included), other
    (wall - assembly - solver: mesh, set-up, the Newton loop's vector work, output);
  explicit: stepping (ns per DoF per increment x DoFs x increments: the force sweep, couplings
    and vector updates of the increments), of which communication, and other (wall -
    stepping: mesh, set-up, the stable-increment estimates, output).

Memory: rank_peak_memory_MiB (VmHWM, the shared libraries included) and the same above a bare
process, whose high-water mark is that of the smallest run (the three-bar with 4 Q1 elements
per bar, one increment) on the same number of ranks. Speed-up and parallel efficiency are
against the 1-rank, 1-thread run.

The 2-rank history is compared with the 1-rank one column by column, each against the scale of
its kind of quantity (all displacements, all velocities, all forces, all energies, ...: the
out-of-plane columns are round-off and would be inflated by their own range).

Prints Markdown tables for doc/parallel.md.

usage: /usr/bin/python3 benchmarks/mpi_scaling.py build/flexmbd [output_root]
       [--cases implicit,klu,explicit4,explicit8] [--repetitions 3] [--no-threads]
       [--end-time CASE=T ...] [--wait-idle SECONDS] [--reuse]
(--wait-idle: before each run, wait up to SECONDS for the other jobs to leave the cores idle;
--reuse: take the runs already measured in output_root, e.g. to go on after an interruption.)"""
import json
import os
import re
import resource
import shutil
import subprocess
import sys
import time

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, '..', 'scripts'))
from history import read_history  # noqa: E402

flexmbd = sys.argv[1]
args = sys.argv[2:]
root = args[0] if args and not args[0].startswith('--') else 'output/benchmarks/mpi_scaling'


def option(name, default):
    return args[args.index(name) + 1] if name in args else default


repetitions = int(option('--repetitions', '3'))
wait_idle = float(option('--wait-idle', '0'))
reuse = '--reuse' in args
with_threads = '--no-threads' not in args

# name: (input, across, solver or explicit increment, end time). The end times give 1-3 min on
# one rank (implicit) and a few minutes at most (explicit 8 x 8) on this machine. The explicit
# runs take a fixed increment just below 0.9 dt_crit (2.41e-7 s at 4 x 4, 1.21e-7 s at 8 x 8):
# the automatic one follows the Lanczos estimate, which differs in its 4th digit between 1 and 2
# ranks (the start vector follows the DoF numbering), and would change the work and the history.
CASES = {
    'implicit': ('three_bar.prm', 4, 'MUMPS', 0.02),
    'klu': ('three_bar.prm', 4, 'KLU', 0.0005),
    'explicit4': ('three_bar_explicit.prm', 4, 2.1e-7, 0.002),
    'explicit8': ('three_bar_explicit.prm', 8, 1.05e-7, 0.0004),
    # Not among the defaults: explicit4 without the joints and the drive (three free bars at
    # rest), for what the couplings, which every rank evaluates whole, cost.
    'free4': ('three_bar_explicit.prm', 4, 2.1e-7, 0.001),
}
for i, a in enumerate(args):
    if a == '--end-time':
        name, value = args[i + 1].split('=')
        CASES[name] = CASES[name][:3] + (float(value),)
cases = option('--cases', 'implicit,klu,explicit4,explicit8').split(',')

# (ranks, threads per rank)
CONFIGURATIONS = [(1, 1), (2, 1)] + ([(1, 2)] if with_threads else [])


def launcher(ranks):
    if ranks == 1:
        return []
    mpiexec = os.environ.get('FLEXMBD_MPIEXEC') or shutil.which('mpiexec') or shutil.which('mpirun')
    if not mpiexec:
        raise SystemExit('no MPI launcher (mpiexec) found; set FLEXMBD_MPIEXEC')
    # For a shared machine: no binding (a rank bound to a busy core could not move), and a
    # waiting rank yields its core instead of spinning, which otherwise starves the rank it
    # waits for when other jobs hold the cores (2-3x slower exchanges measured under load).
    return [mpiexec, '-n', str(ranks), '--bind-to', 'none', '--oversubscribe',
            '--mca', 'mpi_yield_when_idle', '1']


def cpu_counters():
    """(busy CPU seconds of the whole machine, CPU seconds of this script's finished children)."""
    with open('/proc/stat') as f:
        fields = [int(x) for x in f.readline().split()[1:]]
    busy = sum(fields) - fields[3] - fields[4]  # all but idle and iowait
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return busy / os.sysconf('SC_CLK_TCK'), children.ru_utime + children.ru_stime


def wait_for_idle(limit):
    """Wait (at most LIMIT s) until the other jobs use under 0.2 cores over 5 s; returns the
    seconds waited."""
    start = time.time()
    while time.time() - start < limit:
        before = cpu_counters()[0]
        time.sleep(5.0)
        if (cpu_counters()[0] - before) / 5.0 < 0.2:
            break
    return time.time() - start


def run(out, prm, sets, ranks, threads):
    """One run; returns (run_info, history, screen output, other jobs' load); run_info gains
    process_seconds, the whole process (mesh and model set-up, which wall_seconds leaves out,
    included). The load is the CPU the rest of the machine used during the run, in cores: the
    machine's busy time (/proc/stat) less the run's own (its processes' rusage)."""
    measured = os.path.join(out, 'measured.json')
    if reuse and os.path.exists(measured):
        with open(measured) as f:
            info, load = json.load(f)
        return info, read_history(os.path.join(out, 'history.csv')), '', load
    cmd = launcher(ranks) + [flexmbd, 'run', os.path.join(here, '..', 'prm', prm),
                             '--set', f'Output directory={out}']
    for s in sets:
        cmd += ['--set', s]
    env = dict(os.environ, OPENBLAS_NUM_THREADS='1', OMP_NUM_THREADS='1',
               DEAL_II_NUM_THREADS=str(threads),
               OMPI_ALLOW_RUN_AS_ROOT='1', OMPI_ALLOW_RUN_AS_ROOT_CONFIRM='1')
    if wait_idle:
        wait_for_idle(wait_idle)
    busy, own = cpu_counters()
    start = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    elapsed = time.time() - start
    busy_after, own_after = cpu_counters()
    load = max(0.0, (busy_after - busy) - (own_after - own)) / elapsed
    if p.returncode != 0:
        raise SystemExit(f'flexmbd failed ({p.returncode}): ' + ' '.join(cmd) + '\n'
                         + p.stdout[-2000:] + p.stderr[-2000:])
    with open(os.path.join(out, 'run_info.json')) as f:
        info = json.load(f)
    info['process_seconds'] = elapsed
    info['process_cpu_seconds'] = own_after - own
    with open(measured, 'w') as f:
        json.dump([info, load], f)
    return info, read_history(os.path.join(out, 'history.csv')), p.stdout, load


def case_sets(name):
    prm, across, how, end_time = CASES[name]
    sets = [f'Mesh/Elements across={across}', f'Time integration/End time={end_time}',
            'Output/VTU interval=0']
    # History rows often enough for the comparison of 1 and 2 ranks (every increment of the
    # implicit runs, every 1e-5 s of the explicit ones).
    if is_explicit(name):
        sets += ['Explicit/Increment=Fixed', f'Time integration/Time step size={how}',
                 'Output/Output interval=1e-5']
        if name == 'free4':
            sets += ['Joints=', 'Loads=']
    else:
        sets += [f'Linear solver/Type={how}', 'Output/Output interval=2.5e-4']
    return prm, sets


def is_explicit(name):
    return CASES[name][0] == 'three_bar_explicit.prm'


def bare_memory(ranks):
    """VmHWM per rank of the smallest run: libraries, MPI and a tiny model."""
    out = os.path.join(root, f'bare_{ranks}')
    info, _, _, _ = run(out, 'three_bar.prm', ['Mesh/Elements along=4', 'Discretization/Polynomial degree=1',
                                               'Time integration/End time=2.5e-4',
                                               'Output/VTU interval=0'], ranks, 1)
    return info['rank_peak_memory_MiB']


# The kind of quantity of a history column, by its name: each column is compared against the
# largest magnitude of its kind.
KINDS = [('time', r'^time$'), ('energy', r'^(E_|W_)'), ('displacement', r'_u[xyz]$|_defl$'),
         ('gap', r'_gap$'),
         ('velocity', r'_v[xyz]$'), ('force', r'_F[xyz]$'), ('moment', r'_M'),
         ('angle', r'_tilt$|_angle$'), ('stress', r'_(vm|s[xyz]{2}|p)$')]


DRIVE_MOMENT = 2e4  # N mm, Load DRIVE of both inputs


def kind_of(column):
    for kind, pattern in KINDS:
        if re.search(pattern, column):
            return kind
    return 'other: ' + column


def compare(reference, other):
    """Largest |other - reference| per kind of quantity, relative to the kind's scale; returns
    {kind: (relative difference, worst column, scale)}."""
    n = min(len(reference['time']), len(other['time']))
    scales = {}
    for c, values in reference.items():
        k = kind_of(c)
        scales[k] = max(scales.get(k, 0.0), float(np.abs(values[:n]).max()))
    # The only moments in the history are the joints' tilting moments, round-off in this planar
    # mechanism: their scale is the drive's moment M0.
    scales['moment'] = max(scales.get('moment', 0.0), DRIVE_MOMENT)
    worst = {}
    for c, values in reference.items():
        k = kind_of(c)
        d = float(np.abs(other[c][:n] - values[:n]).max()) / (scales[k] or 1.0)
        if k not in worst or d > worst[k][0]:
            worst[k] = (d, c, scales[k])
    if len(reference['time']) != len(other['time']):
        worst['rows'] = (float('inf'), f'{len(reference["time"])} against {len(other["time"])} rows', 0)
    return worst


def split(info, explicit):
    """(compute or stepping, solver, other) seconds of a run."""
    wall = info['wall_seconds']
    if explicit:
        stepping = info['ns_per_dof_per_step'] * 1e-9 * info['dofs'] * info['increments']
        return stepping, 0.0, wall - stepping
    solver = info['factorization_seconds'] + info['linear_solve_seconds']
    return info['assembly_seconds'], solver, wall - info['assembly_seconds'] - solver


os.makedirs(root, exist_ok=True)
results = {}  # (case, ranks, threads) -> list of (info, history, load)
bare = {}
started = time.time()
for ranks in sorted({r for r, _ in CONFIGURATIONS}):
    bare[ranks] = bare_memory(ranks)
    print(f'bare process, {ranks} rank(s): VmHWM ' + ', '.join(f'{m:.0f}' for m in bare[ranks]) + ' MiB',
          flush=True)
for repetition in range(repetitions):
    for name in cases:
        prm, sets = case_sets(name)
        for ranks, threads in CONFIGURATIONS:
            if name == 'klu' and (threads > 1 or repetition > 0):
                continue  # once, to show the gather
            out = os.path.join(root, f'{name}_{ranks}r{threads}t_{repetition}')
            info, h, screen, load = run(out, prm, sets, ranks, threads)
            results.setdefault((name, ranks, threads), []).append((info, h, load))
            comm = info.get('rank_communication_seconds', [0.0])
            print(f'{name}, {ranks} rank(s) x {threads} thread(s), repetition {repetition}: '
                  f'{info["wall_seconds"]:.1f} s wall (other jobs {load:.2f} cores), communication '
                  f'{max(comm):.2f}/{min(comm):.2f} s [{time.time() - started:.0f} s so far]',
                  flush=True)


def fastest(key):
    return min(results[key], key=lambda r: r[0]['wall_seconds'])


# Every run, for the record (the tables keep the fastest of each configuration).
with open(os.path.join(root, 'runs.json'), 'w') as f:
    json.dump([dict(case=k[0], ranks=k[1], threads=k[2], load=r[2], **r[0])
               for k, runs in results.items() for r in runs], f, indent=1)

print('\n| case | across | DoFs | increments | ranks x threads | process s | wall s | '
      'assembly / stepping s | solver s | communication s (max / min rank) | other s | speed-up | '
      'efficiency | peak memory per rank MiB | above a bare process MiB | owned DoFs per rank | '
      'ghost DoFs per rank | other jobs, cores (this run; all repetitions) |')
print('|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|')
for name in cases:
    explicit = is_explicit(name)
    base = fastest((name, 1, 1))[0]['wall_seconds']
    for ranks, threads in CONFIGURATIONS:
        if (name, ranks, threads) not in results:
            continue
        info, _, _ = fastest((name, ranks, threads))
        loads = [r[2] for r in results[(name, ranks, threads)]]
        load = fastest((name, ranks, threads))[2]
        compute, solver, other = split(info, explicit)
        comm = info['rank_communication_seconds']
        memory = info['rank_peak_memory_MiB']
        above = [m - bare[ranks][k] for k, m in enumerate(memory)]
        speedup = base / info['wall_seconds']
        cores = ranks * threads
        per_rank = lambda values, f='{:.0f}': ' / '.join(f.format(v) for v in values)  # noqa: E731
        print(f'| {name} | {CASES[name][1]} x {CASES[name][1]} | {info["dofs"]:,} | {info["increments"]} | '
              f'{ranks} x {threads} | {info["process_seconds"]:.1f} | {info["wall_seconds"]:.1f} | {compute:.1f} | '
              f'{(f"{solver:.1f}" if not explicit else "-")} | {max(comm):.2f} / {min(comm):.2f} | '
              f'{other:.1f} | {speedup:.2f} | {speedup / cores:.2f} | {per_rank(memory)} | '
              f'{per_rank(above)} | {per_rank(info["rank_owned_dofs"], "{:,.0f}")} | '
              f'{per_rank(info["rank_ghost_dofs"], "{:,.0f}")} | {load:.2f} ({min(loads):.2f}-{max(loads):.2f}) |')

print('\nPer-rank rates of the fastest runs:')
for name in cases:
    explicit = is_explicit(name)
    for ranks, threads in CONFIGURATIONS:
        if (name, ranks, threads) not in results:
            continue
        info, _, _ = fastest((name, ranks, threads))
        n = info['increments']
        if explicit:
            print(f'  {name} {ranks}x{threads}: {info["ns_per_dof_per_step"]:.1f} ns per DoF per increment '
                  f'(x ranks: {ranks * info["ns_per_dof_per_step"]:.1f} ns per owned DoF), '
                  f'{1e3 * split(info, True)[0] / n:.3f} ms per increment, communication '
                  f'{1e6 * max(info["rank_communication_seconds"]) / n:.1f} us per increment, '
                  f'dt {info["end_time"] / n:.3g} s, dt_crit {info["critical_increment_initial"]:.7g} s, '
                  f'{info["stable_increment_refreshes"]:.0f} refreshes ({info["refresh_seconds"]:.2f} s)')
        else:
            f = max(info['factorizations'], 1)
            print(f'  {name} {ranks}x{threads}: {info["newton_iterations"]} Newton iterations, '
                  f'{info["factorizations"]} factorizations at {info["factorization_seconds"] / f:.3f} s, '
                  f'solves {1e3 * info["linear_solve_seconds"] / info["newton_iterations"]:.1f} ms each, '
                  f'assembly {1e3 * info["assembly_seconds"] / info["newton_iterations"]:.1f} ms per iteration, '
                  f'factor entries {info.get("factor_nonzeros", 0) / 1e6:.1f} M')

print('\nSame history on 2 ranks (and with 2 threads) as on 1 rank: largest difference per kind of '
      'quantity over its scale (worst column)')
for name in cases:
    reference = fastest((name, 1, 1))[1]
    for ranks, threads in CONFIGURATIONS[1:]:
        if (name, ranks, threads) not in results:
            continue
        worst = compare(reference, fastest((name, ranks, threads))[1])
        print(f'  {name} {ranks}x{threads}: ' + '; '.join(
            f'{k} {d:.1e} ({c})' for k, (d, c, _) in sorted(worst.items()) if k != 'time'))
