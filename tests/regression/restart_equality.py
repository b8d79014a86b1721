"""Checkpoint and restart (doc/outputs.md): a run interrupted by SIGTERM or SIGINT at a known
increment (the FLEXMBD_TEST_SIGNAL_AT_INCREMENT hook raises the real signal) exits with
143 / 130 and status "interrupted"; `--restart` then continues it, and its history.csv rows,
solution.pvd and VTU files equal an uninterrupted run's bit for bit. For FE HHT (also with
Krylov-accelerated modified Newton), explicit
central differences, multibody HHT and multibody BDF (IDA's step history restored); also a run continued twice, a completed run continued
to a later End time, and the refusals (no checkpoint, another model's)."""
import json
import os
import shutil
import subprocess

from _harness import FLEXMBD, prm, finish, check, history_rows, vtu_text

root = os.path.join(os.getcwd(), 'regression_output', 'restart_equality')
shutil.rmtree(root, ignore_errors=True)


def run(input_file, name, sets, hook=None, restart=False):
    out = os.path.join(root, name)
    cmd = [FLEXMBD, 'run', input_file, '--set', 'Output directory=' + out]
    for s in sets:
        cmd += ['--set', s]
    if restart:
        cmd.append('--restart')
    env = dict(os.environ, OPENBLAS_NUM_THREADS='1')
    env.pop('FLEXMBD_TEST_SIGNAL_AT_INCREMENT', None)
    if hook:
        env['FLEXMBD_TEST_SIGNAL_AT_INCREMENT'] = hook
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    return p, out


def same_outputs(label, reference, restarted):
    a, b = history_rows(reference), history_rows(restarted)
    check(f'{label}: history.csv rows equal bit for bit ({len(a) - 1} rows)', a == b,
          '' if a == b else f'first difference at row {next(i for i, (x, y) in enumerate(zip(a, b)) if x != y) if len(a) == len(b) else "count"}')
    pvd_a = os.path.join(reference, 'solution.pvd')
    if os.path.exists(pvd_a):
        frames = sorted(os.listdir(os.path.join(reference, 'solution')))
        equal = vtu_text(pvd_a) == vtu_text(os.path.join(restarted, 'solution.pvd')) and all(
            vtu_text(os.path.join(reference, 'solution', f)) ==
            vtu_text(os.path.join(restarted, 'solution', f)) for f in frames)
        check(f'{label}: solution.pvd and its {len(frames)} VTU files equal', equal)


def interrupted(label, p, out, code):
    info = json.load(open(os.path.join(out, 'run_info.json')))
    check(f'{label}: exit {p.returncode} (expected {code}), status "{info["status"]}"',
          p.returncode == code and info['status'] == 'interrupted' and '--restart' in p.stderr,
          p.stderr.strip()[-300:])


def equality(label, input_file, sets, hook, code):
    full, ref = run(input_file, label + '_full', sets)
    check(f'{label}: uninterrupted run', full.returncode == 0, full.stderr[-300:])
    p, out = run(input_file, label + '_cut', sets, hook=hook)
    interrupted(label, p, out, code)
    p, _ = run(input_file, label + '_cut', sets, restart=True)
    check(f'{label}: restarted run completes', p.returncode == 0 and 'restarted at t' in p.stdout,
          p.stderr[-300:])
    info = json.load(open(os.path.join(out, 'run_info.json')))
    check(f'{label}: run_info "completed", restarted_from set',
          info['status'] == 'completed' and 'restarted_from' in info)
    same_outputs(label, ref, out)
    return ref


three_bar = prm('three_bar.prm')
coarse = ['Mesh/Elements along=4', 'Time integration/End time=0.02', 'Output/VTU interval=0.005']
ref = equality('fe_hht', three_bar, coarse, '37', 143)

# Krylov-accelerated modified Newton: the kept factorization (re-formed where it was) and the
# renewal rule's state (its cost, the price paid since the last renewal) come back; the cost
# is given, so that the uninterrupted run renews where the interrupted one did.
equality('fe_krylov', three_bar, coarse + ['Newton/Tangent update=Krylov', 'Newton/Renewal cost=6'],
         '37', 143)

# Interrupted twice (the second time during the restarted run), then completed.
p, out = run(three_bar, 'fe_hht_twice', coarse, hook='20')
interrupted('fe_hht twice, first', p, out, 143)
p, out = run(three_bar, 'fe_hht_twice', coarse, hook='50:INT', restart=True)
interrupted('fe_hht twice, second', p, out, 130)
p, out = run(three_bar, 'fe_hht_twice', coarse, restart=True)
check('fe_hht twice: completes', p.returncode == 0, p.stderr[-300:])
same_outputs('fe_hht interrupted twice', ref, out)
check('fe_hht twice: the newest two checkpoints kept',
      len(os.listdir(os.path.join(out, 'checkpoints'))) == 2, str(os.listdir(os.path.join(out, 'checkpoints'))))

# A completed run continued to a later End time equals a run to that time.
longer = coarse[:1] + ['Time integration/End time=0.03', 'Output/VTU interval=0.005']
p, ref_long = run(three_bar, 'fe_hht_longer_full', longer)
p, out = run(three_bar, 'fe_hht_full', longer, restart=True)
check('fe_hht: a completed run continued to a later End time', p.returncode == 0, p.stderr[-300:])
same_outputs('fe_hht continued to 0.03 s', ref_long, out)

# Explicit central differences (the stable increment re-estimated every 50 increments).
wave = prm('three_bar_wave.prm')
equality('explicit', wave, ['Mesh/Elements along=4', 'Time integration/End time=2e-4',
                            'Explicit/Refresh interval=50', 'Output/VTU interval=5e-5'], '120:INT', 130)

# Multibody HHT with the reduced three-bar.
rom = prm('three_bar_rom.prm')
equality('multibody_hht', rom, ['Mesh/Elements along=4', 'Time integration/End time=0.05',
                                'Time integration/Scheme=HHT', 'Output/VTU interval=0.01'], '77', 143)

# Multibody BDF (SUNDIALS IDA): the rigid three-bar and the reduced one.
equality('multibody_bdf_rigid', prm('three_bar_rigid.prm'), ['Time integration/End time=0.1'], '37', 143)
equality('multibody_bdf_reduced', rom, ['Mesh/Elements along=4', 'Time integration/End time=0.05',
                                        'Time integration/Scheme=BDF'], '23:INT', 130)

# A second signal ends the process at once; the outputs are still whole.
p, out = run(three_bar, 'fe_hht_second_signal', coarse, hook='30:TWICE')
lines = history_rows(out)
check(f'a second signal ends at once (exit {p.returncode}), history.csv has {len(lines) - 1} whole rows',
      p.returncode == -15 and len(lines) > 2 and all(len(l.split(',')) == len(lines[0].split(',')) for l in lines))

# Refusals: no checkpoint, a checkpoint of another model, BDF.
p, _ = run(three_bar, 'no_checkpoint', coarse, restart=True)
check('--restart without a checkpoint: exit 2, says so', p.returncode == 2 and 'no checkpoint' in p.stderr,
      p.stderr.strip())
p, _ = run(three_bar, 'fe_hht_cut', ['Mesh/Elements along=6'] + coarse[1:], restart=True)
check("--restart from another model's checkpoint: exit 2, names what differs",
      p.returncode == 2 and 'another model' in p.stderr and 'mesh is' in p.stderr and 'three_bar.prm' in p.stderr,
      p.stderr.strip())
p, _ = run(three_bar, 'fe_hht_cut', coarse + ['Time integration/Scheme=Newmark'], restart=True)
check("--restart with another scheme: exit 2", p.returncode == 2 and 'scheme' in p.stderr, p.stderr.strip())
finish()
