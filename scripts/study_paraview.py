"""The study's ParaView step: renders the stress wave of the finest explicit short analysis
with scripts/paraview_wave.py (xvfb-run -a pvbatch) into OUTPUT/figures/wave/, unless the
frames there were made from the same run and the same script (render_stamp.json)."""
import hashlib
import json
import os
import shutil
import subprocess
import time

here = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(here, 'paraview_wave.py')


def pvbatch(arguments, attempts=4):
    """xvfb-run -a pvbatch paraview_wave.py ARGUMENTS. Retried when pvbatch finds no X server:
    seen here, one of three back-to-back starts failed with 'bad X server connection'
    (DISPLAY=:99; the cause, some race of xvfb-run -a, is not pinned down)."""
    for attempt in range(attempts):
        p = subprocess.run(['xvfb-run', '-a', 'pvbatch', SCRIPT] + list(arguments), capture_output=True, text=True)
        if p.returncode == 0 or 'bad X server connection' not in p.stdout + p.stderr:
            return p
        time.sleep(1.0 + attempt)
    return p


def wave_run(runs):
    """The explicit short analysis on the finest mesh (most elements along)."""
    c = [r for r in runs if r.group == 'short' and r.method == 'FE explicit']
    return max(c, key=lambda r: r.along) if c else None


def render(out, runs):
    """Returns (rendered, message): message is None when the frames are there and current."""
    run = wave_run(runs)
    if run is None:
        return False, None
    folder = os.path.join(out, 'runs', run.name)
    stamp_path = os.path.join(folder, 'stamp.json')
    if not os.path.exists(stamp_path):
        return False, f'ParaView frames not made: {run.name} has no results'
    stamp = hashlib.sha256(open(stamp_path, 'rb').read() + open(SCRIPT, 'rb').read()).hexdigest()
    target = os.path.join(out, 'figures', 'wave')
    try:
        if json.load(open(os.path.join(target, 'render_stamp.json')))['stamp'] == stamp:
            return False, None
    except (OSError, ValueError, KeyError):
        pass
    missing = [p for p in ('xvfb-run', 'pvbatch') if shutil.which(p) is None]
    if missing:
        return False, f'ParaView frames not made: {" and ".join(missing)} missing (scripts/setup.sh installs them)'
    partial = target + '.partial'
    shutil.rmtree(partial, ignore_errors=True)
    p = pvbatch([os.path.join(folder, 'solution.pvd'), partial])
    if p.returncode != 0 or not os.path.exists(os.path.join(partial, 'render.json')):
        return False, f'ParaView frames failed (exit {p.returncode}): {(p.stdout + p.stderr).strip()[-800:]}'
    info = json.load(open(os.path.join(partial, 'render.json')))
    info['run'] = run.name
    with open(os.path.join(partial, 'render.json'), 'w') as f:
        json.dump(info, f, indent=1)
    with open(os.path.join(partial, 'render_stamp.json'), 'w') as f:
        json.dump({'stamp': stamp, 'run': run.name}, f)
    shutil.rmtree(target, ignore_errors=True)
    os.replace(partial, target)
    return True, None
