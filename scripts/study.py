"""The comparison study of doc/study.md in one command: runs the study's matrix (FE HHT and
explicit over the refinement family, reduced HHT and BDF, rigid, and the 1 ms short analysis),
skipping runs whose results are up to date, side by side up to --jobs, then writes the report
(scripts/study_report.py) and the ParaView frames of the stress wave (scripts/paraview_wave.py).

usage: study.py [--quick] [--jobs N] [--set "Sub/Entry=value"]... [--output DIR] [--flexmbd EXE]
                [--no-report] [--no-paraview] [--publish DIR]

A run is up to date when its folder holds a stamp (stamp.json, written only after the run
succeeded) whose input hash (the .prm text, the --set list, every file the .prm names that
exists: mesh geometry, tables, reduced models) and executable hash (of flexmbd) equal the
current ones. A run writes into NAME.partial/ and replaces NAME/ only once it succeeded, so a
failed or interrupted run leaves the earlier results whole. The last line of the output says
how many runs were made ("study: ran K of N runs"), which the tests read.
"""
import argparse
import hashlib
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from three_bar_quantities import run_command, solver_environment  # noqa: E402

ROOT = os.path.dirname(here)
PRM = os.path.join(ROOT, 'prm')

# Cost model for the ETA before a run has a measured wall time, from runs on the project's
# machine (doc/benchmarks.md, doc/study.md): HHT with modified Newton and KLU 9.5 us per DoF and
# increment; central differences 0.05 us per DoF and increment (the matrix-free sweep) plus
# 20 us per increment (joints, loads, vector updates); multibody runs a fixed cost.
SECONDS_PER_DOF_INCREMENT = {'implicit': 9.5e-6, 'explicit': 5.0e-8}
SECONDS_PER_EXPLICIT_INCREMENT = 2.0e-5
# Explicit increment: 0.9 dt_crit, proportional to the smallest node spacing (s per mm; Q2:
# 7.23e-7 s at 5 mm on 32 x Q2, Q1: 2.0e-6 s at 10 mm on 16 x Q1).
EXPLICIT_INCREMENT_PER_MM = {1: 2.0e-7, 2: 1.45e-7}


class Run:
    """One flexmbd run of the matrix: its name (the folder under runs/), what it is in the
    report (group, method, mesh) and how it is made (.prm and --set list)."""

    def __init__(self, name, group, method, prm, sets, along=None, degree=None, end_time=None,
                 step=None, fixed_cost=None):
        self.name, self.group, self.method, self.prm = name, group, method, prm
        self.sets = list(sets)
        self.along, self.degree, self.end_time, self.step = along, degree, end_time, step
        self.fixed_cost = fixed_cost

    def dofs(self):
        # Three bars, 1 x 1 across: (degree * along + 1) node layers of (degree + 1)^2 nodes.
        return 9 * (self.degree * self.along + 1) * (self.degree + 1) ** 2

    def kind(self):
        return 'multibody' if self.fixed_cost is not None else 'explicit' if self.step is None else 'implicit'

    def estimated_seconds(self):
        if self.fixed_cost is not None:
            return self.fixed_cost
        if self.step is None:  # explicit: the increment follows the smallest node spacing
            spacing = min(10.0 / self.degree, 400.0 / self.along / self.degree)
            increments = self.end_time / (EXPLICIT_INCREMENT_PER_MM[self.degree] * spacing)
            return 1.0 + increments * (SECONDS_PER_EXPLICIT_INCREMENT
                                       + SECONDS_PER_DOF_INCREMENT['explicit'] * self.dofs())
        return 1.0 + SECONDS_PER_DOF_INCREMENT['implicit'] * self.end_time / self.step * self.dofs()

    def describe(self):
        return {'name': self.name, 'group': self.group, 'method': self.method, 'prm': self.prm,
                'sets': self.sets, 'elements_along': self.along, 'degree': self.degree}


def mesh_sets(along, degree):
    return [f'Mesh/Elements along={along}', f'Discretization/Polynomial degree={degree}']


def matrix(quick):
    """The study's runs. Full: the refinement family #1-1 ... #4-2 (16 ... 128 elements along,
    Q1 and Q2) with HHT and with explicit central differences, the reduced model (HHT, BDF) and
    the rigid model over 0.25 s, the hybrid model (P FE, Q and L substructures), and the 1 ms
    short analysis explicit and HHT on two meshes
    (plus the reduced model). Quick: the same kinds of run on 8 and 16 elements along, the
    reduced model reduced from the 16-element mesh, the explicit runs without 16 x Q2 (its 0.25 s
    take 1.5 min here), the HHT short analysis over 0.3 ms."""
    sizes = [8, 16] if quick else [16, 32, 64, 128]
    wave_sizes = [8, 16] if quick else [16, 32]
    rom_mesh = ['Mesh/Elements along=16'] if quick else []
    runs = []
    for n in sizes:
        for d in (1, 2):
            runs.append(Run(f'fe_hht_n{n}_q{d}', 'long', 'FE HHT', 'three_bar.prm',
                            mesh_sets(n, d) + ['Output/VTU interval=0'], n, d, 0.25, 2.5e-4))
            if quick and n * d > 16:
                continue  # the quick matrix' explicit runs: 8 x Q1, 8 x Q2, 16 x Q1
            runs.append(Run(f'fe_explicit_n{n}_q{d}', 'long', 'FE explicit', 'three_bar_explicit.prm',
                            mesh_sets(n, d) + ['Output/VTU interval=0'], n, d, 0.25))
    rom_along = 16 if quick else 32
    runs.append(Run('rom_hht', 'long', 'reduced HHT', 'three_bar_rom.prm', rom_mesh, rom_along, 2,
                    fixed_cost=4.0))
    runs.append(Run('rom_bdf', 'long', 'reduced BDF', 'three_bar_rom.prm',
                    rom_mesh + ['Time integration/Scheme=BDF'], rom_along, 2, fixed_cost=5.0))
    runs.append(Run('rigid_bdf', 'long', 'rigid BDF', 'three_bar_rigid.prm', [], 8, 2, fixed_cost=1.0))
    # P full FE, Q and L substructures (doc/theory.md Sec. 3.2), on the reduced model's mesh.
    runs.append(Run('hybrid_hht', 'long', 'hybrid HHT', 'three_bar_hybrid.prm',
                    rom_mesh + ['Output/VTU interval=0'], rom_along, 2, 0.25, 2.5e-4))
    wave_end = 3e-4 if quick else 1e-3
    for n in wave_sizes:
        # A VTU frame every 10 us: the front moves about 21 mm between frames (ParaView).
        runs.append(Run(f'wave_explicit_n{n}_q2', 'short', 'FE explicit', 'three_bar_wave.prm',
                        mesh_sets(n, 2) + ['Output/VTU interval=1e-5'], n, 2, 1e-3))
        runs.append(Run(f'wave_hht_n{n}_q2', 'short', 'FE HHT', 'three_bar_wave_hht.prm',
                        mesh_sets(n, 2) + ['Output/VTU interval=0', f'Time integration/End time={wave_end}'],
                        n, 2, wave_end, 1e-7))
    # The reduced model on the short analysis: its modal basis has no wave front to carry.
    runs.append(Run('wave_rom_hht', 'short', 'reduced HHT', 'three_bar_rom.prm',
                    rom_mesh + ['Amplitude UP/End time=2e-5', 'Time integration/End time=1e-3',
                                'Time integration/Time step size=1e-6', 'Output/Output interval=1e-6'],
                    rom_along, 2, fixed_cost=4.0))
    return runs


# ---------------------------------------------------------------------------------------------
# Stamps: what makes a run's results up to date.

def file_hash(path):
    h = hashlib.sha256()
    with open(path, 'rb') as f:
        for block in iter(lambda: f.read(1 << 20), b''):
            h.update(block)
    return h.hexdigest()


def referenced_files(prm_path, sets):
    """Files the input names (values that resolve, relative to the .prm's folder, to an
    existing file: the mesh geometry, tables, reduced-model files), the --set values included."""
    values = re.findall(r'^\s*set\s+[^=]+=\s*(.+?)\s*$', open(prm_path).read(), re.M)
    values += [s.split('=', 1)[1].strip() for s in sets if '=' in s]
    folder = os.path.dirname(os.path.abspath(prm_path))
    files = []
    for v in values:
        path = os.path.normpath(os.path.join(folder, v))
        if os.path.isfile(path) and path not in files:
            files.append(path)
    return sorted(files)


def input_hash(prm_path, sets):
    h = hashlib.sha256()
    h.update(open(prm_path, 'rb').read())
    for s in sets:
        h.update(b'\0set ' + s.encode())
    for path in referenced_files(prm_path, sets):
        h.update(b'\0file ' + os.path.relpath(path, ROOT).encode() + b' ' + file_hash(path).encode())
    return h.hexdigest()


def read_stamp(folder):
    try:
        with open(os.path.join(folder, 'stamp.json')) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def write_json(path, data):
    """Written whole: to a temporary file, then renamed."""
    with open(path + '.tmp', 'w') as f:
        json.dump(data, f, indent=1)
    os.replace(path + '.tmp', path)


# ---------------------------------------------------------------------------------------------
# The scheduler: runs side by side, one progress line.

class Progress:
    def __init__(self, total_estimate, jobs):
        self.start = time.time()
        self.total_estimate, self.jobs = total_estimate, jobs
        self.tty = sys.stderr.isatty()
        self.last_line = 0.0

    def show(self, done, total, running, remaining_estimate, force=False):
        now = time.time()
        if not force and (now - self.last_line < (1.0 if self.tty else 30.0)):
            return
        self.last_line = now
        eta = remaining_estimate / self.jobs
        names = ', '.join(r.name for r in running) or '-'
        line = (f'study: {done}/{total} runs done, {time.time() - self.start:.0f} s elapsed, '
                f'ETA {eta:.0f} s; running {names}')
        if self.tty:
            sys.stderr.write('\r' + line[:160].ljust(160))
        else:
            sys.stderr.write(line + '\n')
        sys.stderr.flush()

    def message(self, text):
        sys.stderr.write(('\r' + ' ' * 160 + '\r' if self.tty else '') + text + '\n')
        sys.stderr.flush()


def resumable(partial, start):
    """Whether partial/ holds a checkpoint of an attempt with the same input and executable."""
    try:
        with open(os.path.join(partial, 'start.json')) as f:
            same = json.load(f) == start
        return same and any(n.endswith('.h5') for n in os.listdir(os.path.join(partial, 'checkpoints')))
    except (OSError, ValueError):
        return False


def execute(todo, flexmbd, runs_dir, exe_hash, user_sets, jobs, costs):
    """Runs `todo` ([(run, input_hash)]), longest first, up to `jobs` at once. Returns the
    names of the failed runs with their messages."""
    pending = sorted(todo, key=lambda x: -costs[x[0].name])
    running = {}  # Popen -> (run, hash, start, partial folder, log file)
    failed = {}
    done = 0
    estimate_done = {k: 0.0 for k in ('implicit', 'explicit', 'multibody')}
    actual_done = dict(estimate_done)
    progress = Progress(sum(costs[r.name] for r, _ in todo), jobs)
    terminated = []

    def on_sigterm(signum, frame):
        terminated.append(signum)
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, on_sigterm)
    try:
        while pending or running:
            while pending and len(running) < jobs:
                run, ihash = pending.pop(0)
                partial = os.path.join(runs_dir, run.name + '.partial')
                start = {'input_hash': ihash, 'executable_hash': exe_hash}
                cmd = run_command(flexmbd, os.path.join(PRM, run.prm), partial, user_sets + run.sets)
                resume = resumable(partial, start)
                if resume:
                    # An interrupted or failed attempt of the same input and executable left a
                    # checkpoint: continue from it (flexmbd's restart equals an uninterrupted run).
                    cmd.append('--restart')
                    progress.message(f'study: {run.name} continues from its checkpoint in {partial}')
                else:
                    shutil.rmtree(partial, ignore_errors=True)
                    os.makedirs(partial)
                    write_json(os.path.join(partial, 'start.json'), start)
                log = open(os.path.join(partial, 'screen.log'), 'a' if resume else 'w')
                p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=solver_environment(),
                                     cwd=ROOT)
                running[p] = (run, ihash, time.time(), partial, log, resume)
            for p in list(running):
                # wait4, not poll: the process's CPU time too (multibody runs do not report it).
                pid, status, usage = os.wait4(p.pid, os.WNOHANG)
                if pid == 0:
                    continue
                p.returncode = os.waitstatus_to_exitcode(status)
                run, ihash, started, partial, log, resumed = running.pop(p)
                log.close()
                wall = time.time() - started
                done += 1
                estimate_done[run.kind()] += costs[run.name]
                actual_done[run.kind()] += wall
                if p.returncode == 0:
                    write_json(os.path.join(partial, 'stamp.json'),
                               {'input_hash': ihash, 'executable_hash': exe_hash, 'wall_seconds': wall,
                                'cpu_seconds': usage.ru_utime + usage.ru_stime,
                                'jobs': jobs, 'restarted': resumed, 'prm': run.prm, 'sets': user_sets + run.sets})
                    final = os.path.join(runs_dir, run.name)
                    old = final + '.old'
                    shutil.rmtree(old, ignore_errors=True)
                    # No interruption between the two renames (delivered right after).
                    signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM})
                    if os.path.exists(final):
                        os.replace(final, old)
                    os.replace(partial, final)
                    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT, signal.SIGTERM})
                    shutil.rmtree(old, ignore_errors=True)
                    progress.message(f'study: {run.name} done in {wall:.1f} s')
                else:
                    text = open(os.path.join(partial, 'screen.log')).read()
                    errors = [line for line in text.splitlines() if line.startswith('flexmbd:')]
                    failed[run.name] = (errors[-1] if errors else text.strip()[-500:])
                    progress.message(f'study: {run.name} FAILED (exit {p.returncode}): {failed[run.name]}'
                                     f' (its screen output: {partial}/screen.log)')
            # The estimates of each kind scaled by what that kind's finished runs took (the
            # machine's load and the runs side by side change it).
            scale = {k: actual_done[k] / estimate_done[k] if estimate_done[k] > 0 else 1.0 for k in actual_done}
            remaining = sum(costs[r.name] * scale[r.kind()] for r, _ in pending) + sum(
                max(costs[r.name] * scale[r.kind()] - (time.time() - s), 0.0) for r, _, s, *_ in running.values())
            progress.show(done, len(todo), [v[0] for v in running.values()], remaining,
                          force=not (pending or running))
            time.sleep(0.2)
    except KeyboardInterrupt:
        # Ctrl-C reached the runs too (same process group); a SIGTERM of the driver is passed
        # on. Each run finishes its increment, writes a checkpoint and exits; the next
        # run_study.sh continues it from there (resumable).
        progress.message('study: interrupted; the runs under way write their checkpoints')
        for p in running:
            if terminated:
                p.send_signal(signal.SIGTERM)
        for p in running:
            try:
                p.wait(timeout=300)
            except subprocess.TimeoutExpired:
                p.kill()
        raise SystemExit(130)
    if progress.tty:
        sys.stderr.write('\n')
    return failed


def dry_run(runs, flexmbd, runs_dir, user_sets):
    """Every run's input checked by flexmbd (--dry-run) into NAME.check/, removed after."""
    bad = 0
    for run in runs:
        folder = os.path.join(runs_dir, run.name + '.check')
        cmd = run_command(flexmbd, os.path.join(PRM, run.prm), folder, user_sets + run.sets) + ['--dry-run']
        p = subprocess.run(cmd, capture_output=True, text=True, env=solver_environment(), cwd=ROOT)
        dofs = re.search(r'DoFs\s+(\d+)', p.stdout)
        print(f'study: {run.name}: ' + (f'input ok{", " + dofs.group(1) + " DoFs" if dofs else ""}' if p.returncode == 0
                                         else f'FAILED: {(p.stderr or p.stdout).strip()[-500:]}'), flush=True)
        bad += p.returncode != 0
        shutil.rmtree(folder, ignore_errors=True)
    print(f'study: checked {len(runs)} runs, {bad} failed', flush=True)
    return 1 if bad else 0


def publish(out, target):
    """The report and its figures (links are relative) into target, replacing what was there."""
    os.makedirs(target, exist_ok=True)
    for name in ('report.md', 'report.html'):
        shutil.copy2(os.path.join(out, name), os.path.join(target, name))
    shutil.rmtree(os.path.join(target, 'figures'), ignore_errors=True)
    shutil.copytree(os.path.join(out, 'figures'), os.path.join(target, 'figures'))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--quick', action='store_true', help='the short subset (under 5 minutes)')
    ap.add_argument('--jobs', type=int, default=os.cpu_count(), help='runs side by side')
    ap.add_argument('--set', action='append', default=[], dest='sets', metavar='Sub/Entry=value',
                    help='applied to every run, before the matrix\'s own mesh and scheme entries')
    ap.add_argument('--output', default=os.path.join(ROOT, 'output', 'study'))
    ap.add_argument('--flexmbd', default=os.path.join(ROOT, 'build', 'flexmbd'))
    ap.add_argument('--no-report', action='store_true')
    ap.add_argument('--no-paraview', action='store_true')
    ap.add_argument('--only', metavar='NAME,...', help='make only these runs of the matrix (names as in runs/)')
    ap.add_argument('--dry-run', action='store_true',
                    help='only check every run\'s input (flexmbd run --dry-run: parse, mesh, count DoFs)')
    ap.add_argument('--publish', metavar='DIR',
                    help='copy report.md, report.html and figures/ to DIR (e.g. doc/study) afterwards')
    args = ap.parse_args()
    if args.jobs < 1:
        ap.error('--jobs must be at least 1')
    for s in args.sets:
        if '=' not in s:
            ap.error(f'--set "{s}": expected Subsection/Entry=value')
    flexmbd = os.path.abspath(args.flexmbd)
    if not os.access(flexmbd, os.X_OK):
        ap.error(f'{flexmbd}: not an executable (build flexmbd first: scripts/setup.sh)')
    out = os.path.abspath(args.output)
    runs_dir = os.path.join(out, 'runs')
    os.makedirs(runs_dir, exist_ok=True)

    runs = matrix(args.quick)
    selected = {r.name for r in runs}
    if args.only:
        selected = set(args.only.split(','))
        unknown = selected - {r.name for r in runs}
        if unknown:
            ap.error(f'--only: no run {", ".join(sorted(unknown))} in the matrix; its runs: '
                     + ', '.join(r.name for r in runs))
    if args.dry_run:
        return dry_run(runs, flexmbd, runs_dir, args.sets)
    exe_hash = file_hash(flexmbd)
    todo, costs, stale = [], {}, set()
    for run in runs:
        ihash = input_hash(os.path.join(PRM, run.prm), args.sets + run.sets)
        stamp = read_stamp(os.path.join(runs_dir, run.name))
        costs[run.name] = stamp['wall_seconds'] if stamp else run.estimated_seconds()
        current = stamp and stamp['input_hash'] == ihash and stamp['executable_hash'] == exe_hash
        if not current and run.name in selected:
            todo.append((run, ihash))
        elif not current:
            stale.add(run.name)
    print(f'study: {len(runs)} runs in the {"quick" if args.quick else "full"} matrix, '
          f'{len(runs) - len(todo) - len(stale)} up to date, '
          + (f'{len(stale)} out of date but not selected, ' if stale else '')
          + f'{len(todo)} to run with {args.jobs} side by side '
          f'(estimate {sum(costs[r.name] for r, _ in todo) / args.jobs:.0f} s)', flush=True)
    failed = execute(todo, flexmbd, runs_dir, exe_hash, args.sets, args.jobs, costs)
    ran = {r.name for r, _ in todo}
    write_json(os.path.join(out, 'study.json'),
               {'quick': args.quick, 'sets': args.sets, 'flexmbd': flexmbd,
                'runs': [dict(r.describe(), status='failed' if r.name in failed else 'ran' if r.name in ran
                              else 'not made' if r.name in stale else 'up to date') for r in runs],
                'failed': failed})

    rendered = False
    status = 1 if failed else 0
    if not args.no_report:
        import study_report
        if not args.no_paraview:
            import study_paraview
            current = [r for r in runs if r.name not in failed and r.name not in stale]
            rendered, message = study_paraview.render(out, current)
            if message:
                print('study: ' + message, flush=True)
                status = 1
        study_report.write(out)
        print(f'study: report {os.path.join(out, "report.md")} and report.html', flush=True)
        if args.publish:
            publish(out, os.path.abspath(args.publish))
            print(f'study: report copied to {args.publish}', flush=True)
    print(f'study: ran {len(todo)} of {len(runs)} runs, {len(failed)} failed; '
          f'ParaView frames {"rendered" if rendered else "up to date or skipped"}', flush=True)
    return status


if __name__ == '__main__':
    sys.exit(main())
