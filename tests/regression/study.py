"""The comparison study (scripts/study.py, doc/study.md), quick matrix:
- the input hash changes with the .prm, the --set list and the mesh geometry it names;
- a fresh run makes every run of the matrix; a rerun with nothing changed makes none and does
  not render the ParaView frames again;
- a variant whose input is bad fails every run with flexmbd's message, exits non-zero and
  leaves the earlier results whole (the next rerun makes none again);
- runs stopped by SIGTERM (theirs, or the study's, passed on) continue from their checkpoints at
  the next study and end with the uninterrupted runs' history, row for row;
- the report holds every section, table and figure; each PNG is a real image of plausible size
  (its header decoded), the GIF too;
- numbers of the tables equal what the runs' history.csv and run_info.json give, recomputed
  here independently (increments, Newton iterations, wall time, peak stress, a difference, an
  arrival time);
- the ParaView frames' colour range equals the von Mises range over all VTU frames, read here
  with VTK's own reader; a given range is used as given.
usage: study.py FLEXMBD SOURCE_DIR"""
import json
import os
import re
import shutil
import signal
import struct
import subprocess
import sys
import time

import numpy as np

from _harness import check_close, check_below, finish, FLEXMBD, SOURCE, failures
from history import read_history

out = os.path.join(os.getcwd(), 'regression_output', 'study')
shutil.rmtree(out, ignore_errors=True)
driver = [sys.executable, os.path.join(SOURCE, 'scripts', 'study.py'), '--quick', '--jobs', '2',
          '--output', out, '--flexmbd', FLEXMBD]


def study(*extra):
    p = subprocess.run(driver + list(extra), capture_output=True, text=True)
    print(p.stdout.strip().splitlines()[-1] if p.stdout.strip() else '(no output)')
    ran = re.search(r'study: ran (\d+) of (\d+) runs, (\d+) failed', p.stdout)
    if not ran:
        print(p.stdout[-3000:], p.stderr[-3000:])
        raise SystemExit('the study did not finish')
    return p, int(ran.group(1)), int(ran.group(2)), int(ran.group(3))


def check(what, ok, detail=''):
    print(('  ok    ' if ok else '  FAIL  ') + what + (f': {detail}' if detail else ''))
    if not ok:
        failures.append(what)


# 0. What makes a run out of date: the .prm, the --set list and the files it names (the .geo).
sys.path.insert(0, os.path.join(SOURCE, 'scripts'))
import study as driver_module  # noqa: E402
copy = os.path.join(os.getcwd(), 'regression_output', 'study_hash')
shutil.rmtree(copy, ignore_errors=True)
os.makedirs(os.path.join(copy, 'prm'))
shutil.copytree(os.path.join(SOURCE, 'meshes'), os.path.join(copy, 'meshes'))
shutil.copy(os.path.join(SOURCE, 'prm', 'three_bar.prm'), os.path.join(copy, 'prm'))
prm_copy = os.path.join(copy, 'prm', 'three_bar.prm')
named = driver_module.referenced_files(prm_copy, [])
check('the stamp covers the mesh geometry the .prm names', named == [os.path.join(copy, 'meshes', 'three_bar.geo')],
      str(named))
base = driver_module.input_hash(prm_copy, ['Mesh/Elements along=8'])
check('another --set value changes the input hash', base != driver_module.input_hash(prm_copy, ['Mesh/Elements along=9']))
with open(os.path.join(copy, 'meshes', 'three_bar.geo'), 'a') as f:
    f.write('// changed\n')
changed_geo = driver_module.input_hash(prm_copy, ['Mesh/Elements along=8'])
check('a changed .geo changes the input hash', changed_geo != base)
with open(prm_copy, 'a') as f:
    f.write('# changed\n')
check('a changed .prm changes the input hash',
      driver_module.input_hash(prm_copy, ['Mesh/Elements along=8']) != changed_geo)

# 1. Fresh, then again with nothing changed.
p, ran, total, failed = study()
check('fresh study exits 0', p.returncode == 0, p.stderr[-2000:] if p.returncode else '')
check('fresh study makes every run', ran == total and failed == 0, f'{ran} of {total}, {failed} failed')
check('fresh study renders the ParaView frames', 'ParaView frames rendered' in p.stdout)
stamps = {d: open(os.path.join(out, 'runs', d, 'stamp.json')).read() for d in os.listdir(os.path.join(out, 'runs'))}
p, ran, total, failed = study()
check('rerun with nothing changed makes no run', p.returncode == 0 and ran == 0, f'{ran} of {total}')
check('rerun renders no ParaView frame', 'ParaView frames up to date' in p.stdout)

# 2. A bad variant: every run fails with flexmbd's message; the results stay.
p, ran, total, failed = study('--set', 'Output/No such entry=1')
check('bad variant exits non-zero', p.returncode != 0)
check('bad variant: every run fails', failed == total, f'{failed} of {total}')
check('the failure message names the entry', 'No such entry' in p.stderr, p.stderr[-300:])
after = {d: open(os.path.join(out, 'runs', d, 'stamp.json')).read() for d in stamps}
check('earlier results untouched by the failed runs', after == stamps)
p, ran, total, failed = study()
check('rerun after the failed variant makes no run', p.returncode == 0 and ran == 0, f'{ran} of {total}')

# 2b. Interrupted runs continue from their checkpoints, and end as the uninterrupted ones did.
def data_rows(path):
    return [line for line in open(path) if not line.startswith('#')]


resumed = os.path.join(os.getcwd(), 'regression_output', 'study_resume')
shutil.rmtree(resumed, ignore_errors=True)
only = ['--output', resumed, '--no-report', '--only']
p = subprocess.run(driver + only + ['fe_hht_n8_q1,rom_hht'], capture_output=True, text=True,
                   env=dict(os.environ, FLEXMBD_TEST_SIGNAL_AT_INCREMENT='100'))
check('runs stopped by SIGTERM after increment 100: exit non-zero, checkpoints kept', p.returncode != 0 and all(
    os.listdir(os.path.join(resumed, 'runs', n + '.partial', 'checkpoints')) for n in ('fe_hht_n8_q1', 'rom_hht')))
p = subprocess.run(driver + only + ['fe_hht_n8_q1,rom_hht'], capture_output=True, text=True)
check('the next study continues them from their checkpoints', p.returncode == 0 and
      p.stderr.count('continues from its checkpoint') == 2, p.stderr[-1000:])
# The driver itself stopped (SIGTERM) while a run steps: passed on, the run checkpoints, exit 130.
proc = subprocess.Popen(driver + only + ['fe_hht_n8_q2'], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
info_path = os.path.join(resumed, 'runs', 'fe_hht_n8_q2.partial', 'run_info.json')
for _ in range(600):
    if os.path.exists(info_path) and '"running"' in open(info_path).read():
        break
    time.sleep(0.1)
time.sleep(1.0)
proc.send_signal(signal.SIGTERM)
proc.communicate(timeout=300)
check('the study stopped by SIGTERM exits 130', proc.returncode == 130, str(proc.returncode))
p = subprocess.run(driver + only + ['fe_hht_n8_q2'], capture_output=True, text=True)
check('... and the next one continues the run from its checkpoint', p.returncode == 0
      and 'continues from its checkpoint' in p.stderr, p.stderr[-1000:])
for n in ('fe_hht_n8_q1', 'rom_hht', 'fe_hht_n8_q2'):
    check(f'{n} continued from a checkpoint has the uninterrupted history, row for row',
          data_rows(os.path.join(resumed, 'runs', n, 'history.csv')) ==
          data_rows(os.path.join(out, 'runs', n, 'history.csv')))
    check(f'{n}: the stamp says restarted', json.load(open(os.path.join(resumed, 'runs', n, 'stamp.json')))['restarted'])

# 3. The report: sections, tables, figures.
report = open(os.path.join(out, 'report.md')).read()
html = open(os.path.join(out, 'report.html')).read()
for heading in ['## 1. Meshes', '## 2. Solver settings', '## 3. Computing times: Table 11',
                '## 4. Computing times of the short analysis: Table 13', '## 5. Figures',
                '## 6. Differences between the methods', '## 7. Convergence with the mesh',
                '## 8. The stress wave in ParaView', '## 9. Findings']:
    check(f'report has "{heading}"', heading in report)
    check(f'report.html has "{heading[3:]}"', heading[3:] in html)
check('report.html renders the tables', html.count('<table>') == report.count('\n|---|') and html.count('<table>') >= 9,
      f'{html.count("<table>")} tables')
figures = re.findall(r'!\[[^\]]*\]\((figures/[^)]+)\)', report)
expected = ['figures/energies.png', 'figures/von_mises.png', 'figures/stress_wave.png', 'figures/convergence.png',
            'figures/wave/wave.gif'] + [f'figures/kinematics_{p}.png' for p in ['B', 'C', 'P1', 'Q1', 'L1']]
for f in expected:
    check(f'report shows {f}', f in figures)


def image_size(path):
    """(format, width, height) from the file's header: PNG's IHDR chunk, GIF's screen descriptor."""
    head = open(path, 'rb').read(32)
    if head[:8] == b'\x89PNG\r\n\x1a\n' and head[12:16] == b'IHDR':
        return ('PNG',) + struct.unpack('>II', head[16:24])
    if head[:6] in (b'GIF87a', b'GIF89a'):
        return ('GIF',) + struct.unpack('<HH', head[6:10])
    return (None, 0, 0)


for f in figures:
    kind, w, h = image_size(os.path.join(out, f))
    size = os.path.getsize(os.path.join(out, f))
    check(f'{f} is a {f[-3:].upper()} of plausible size', kind == f[-3:].upper() and 300 <= w <= 3000
          and 150 <= h <= 3000 and size > 5000, f'{kind} {w} x {h}, {size} bytes')
findings = report.split('## 9. Findings')[1].strip().splitlines()
check('every finding quotes a number', findings and all(re.search(r'\d', s) for s in findings), f'{len(findings)} findings')


def table_rows(text, first_header):
    """Rows (lists of cells) of the Markdown table whose header starts with first_header."""
    lines = text[text.index('| ' + first_header):].splitlines()
    rows = []
    for line in lines[2:]:
        if not line.startswith('|'):
            break
        rows.append([c.strip() for c in line.strip('|').split('|')])
    return rows


# 4. Numbers of the tables against the runs' files.
def run_files(name):
    folder = os.path.join(out, 'runs', name)
    return read_history(os.path.join(folder, 'history.csv')), json.load(open(os.path.join(folder, 'run_info.json')))


h, info = run_files('fe_hht_n16_q2')
table11 = report.split('## 3.')[1].split('## 4.')[0]
row = [r for r in table_rows(table11, 'method') if r[:2] == ['FE HHT', '16 x Q2']][0]
check('Table 11: increments of FE HHT 16 x Q2 = run_info', int(row[4]) == info['increments'], f'{row[4]}')
check('Table 11: Newton iterations of FE HHT 16 x Q2 = run_info', int(row[5]) == info['newton_iterations'], row[5])
check_close('Table 11: wall s of FE HHT 16 x Q2 against run_info', float(row[6]), info['wall_seconds'], 0.01)
check_close('Table 11: CPU s of FE HHT 16 x Q2 against run_info', float(row[7]), info['cpu_seconds'], 0.01)
check('Table 11: DoFs of FE HHT 16 x Q2 = run_info', int(row[2]) == info['dofs'], row[2])
conv = [r for r in table_rows(report.split('## 7.')[1], 'method') if r[:2] == ['FE HHT', '16 x Q2']][0]
check_close('convergence table: peak von Mises P1 of FE HHT 16 x Q2 against history.csv', float(conv[4]),
            h['P1_vm'].max(), 0.0006)
check_close('convergence table: peak |P1_defl| of FE HHT 16 x Q2 against history.csv', float(conv[7]),
            np.abs(h['P1_defl']).max(), 0.002)
ex_h, ex_info = run_files('fe_explicit_n8_q2')
row = [r for r in table_rows(table11, 'method') if r[:2] == ['FE explicit', '8 x Q2']][0]
check('Table 11: increments of FE explicit 8 x Q2 = run_info', int(row[4]) == ex_info['increments'], row[4])

# The difference of the reduced HHT model against the reference (FE HHT 16 x Q2, the finest FE
# run of the quick matrix): B, C displacement, RMS over the peak, recomputed here.
rom, _ = run_files('rom_hht')
values = []
for c in ['B_ux', 'B_uy', 'C_ux', 'C_uy']:
    y = np.interp(h['time'], rom['time'], rom[c])
    values.append(np.sqrt(np.mean((y - h[c]) ** 2)) / np.abs(h[c]).max())
row = [r for r in table_rows(report.split('## 6.')[1], 'run') if r[0] == 'reduced HHT'][0]
check_close('differences: reduced HHT, B, C displacement against the histories', float(row[1]), max(values), 0.006)
check_below('reduced HHT follows the FE mechanism (B, C RMS / peak)', max(values), 2e-3)

# Arrival of the front at P3 (first time above 1 % of the peak) in the explicit short analysis.
w, _ = run_files('wave_explicit_n16_q2')
arrival = w['time'][np.argmax(w['P3_vm'] > 0.01 * w['P3_vm'].max())]
row = [r for r in table_rows(report.split('## 4.')[1], 'run') if r[0] == 'FE explicit 16 x Q2'][0]
peak, us = row[6].split(' / ')
check_close('Table 13 stations: arrival at P3 against history.csv', float(us), 1e6 * arrival, 0.01)
check_close('Table 13 stations: peak at P3 against history.csv', float(peak), w['P3_vm'].max(), 0.002)

# 5. ParaView: the colour range is the data's over every frame (VTK's reader, not ParaView's).
render = json.load(open(os.path.join(out, 'figures', 'wave', 'render.json')))
import vtk  # noqa: E402  (python3-paraview)
pvd = os.path.join(out, 'runs', 'wave_explicit_n16_q2', 'solution.pvd')
files = re.findall(r'file="([^"]+)"', open(pvd).read())
lo, hi = np.inf, -np.inf
for f in files:
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(os.path.join(os.path.dirname(pvd), f))
    r.Update()
    a = r.GetOutput().GetPointData().GetArray('von_mises')
    vm = np.array([a.GetValue(i) for i in range(a.GetNumberOfTuples())])
    lo, hi = min(lo, vm.min()), max(hi, vm.max())
print(f'  von Mises over {len(files)} VTU frames: {lo:.6g} ... {hi:.6g}')
check('ParaView: range from the data', render['range_source'].startswith('the data'))
check_close('ParaView: colour range top = von Mises max over all frames', render['range'][1], hi, 1e-6)
check_below('ParaView: colour range bottom = von Mises min over all frames', abs(render['range'][0] - lo), 1e-6 * hi)
check('ParaView: frames up to 250 us', len(render['frames']) == sum(1 for t in render['times'] if t <= 2.5e-4) >= 20,
      f'{len(render["frames"])} frames')
for f in render['frames'][::10]:
    kind, fw, fh = image_size(os.path.join(out, 'figures', 'wave', f))
    check(f'ParaView frame {f}: PNG of {render["size"][0]} x {render["size"][1]}',
          kind == 'PNG' and [fw, fh] == render['size'], f'{kind} {fw} x {fh}')
check('ParaView state file', '<ServerManagerState' in open(os.path.join(out, 'figures', 'wave', 'wave.pvsm')).read())
given = os.path.join(out, 'given_range')
import study_paraview  # noqa: E402
p = study_paraview.pvbatch([pvd, given, '--range', '0,50', '--until', '2e-5'])
r = json.load(open(os.path.join(given, 'render.json'))) if p.returncode == 0 else {'range': None}
check('ParaView: a given range is used as given', r['range'] == [0.0, 50.0] and r.get('range_source') == 'given',
      str(r['range']) + p.stderr[-500:])
finish()
