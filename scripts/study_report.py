"""The study's report: output/study/report.md and report.html, generated entirely from the
runs' files (study.json, and per run history.csv, run_info.json, parameters.prm) in the
thesis' order: meshes, solver settings, Table 11 and Table 13 counterparts, figures,
differences between the methods, convergence, the ParaView frames, and findings whose every
sentence quotes a number of the tables above it.

usage: study_report.py OUTPUT_DIR   (scripts/study.py calls it after the runs)"""
import json
import os
import sys

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from three_bar_quantities import (WAVE_STATIONS, arrival_time, crank_angle, front_speed,  # noqa: E402
                                  read_run)

import matplotlib  # noqa: E402
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402

# The thesis' mesh names: #k-d with k = 1 ... 4 for 16 ... 128 elements along, d the degree.
THESIS_MESH = {16: 1, 32: 2, 64: 3, 128: 4}
PROBES = ['B', 'C', 'P1', 'Q1', 'L1']
STATIONS = ['P1', 'P2', 'P3', 'Q1', 'Q2', 'Q3', 'L1', 'L2', 'L3']
# What the thesis reported (doc/benchmarks.md): CPU seconds of its Abaqus beam models.
THESIS_TABLE_11 = {'Abaqus/Standard': (8.1, 39.8), 'Abaqus/Explicit': (19.3, 133.7)}
THESIS_TABLE_13 = {'Abaqus/Standard': (3170, 9551), 'Abaqus/Explicit': (27.2, 92.5)}
# The entries shown per method in the settings table (subsection path in parameters.prm).
SETTINGS = {
    'FE HHT': ['Time integration/Scheme', 'Time integration/HHT alpha', 'Time integration/Time step size',
               'Newton/Tangent update', 'Linear solver/Type', 'Joint A/Penalty factor'],
    'FE explicit': ['Time integration/Scheme', 'Explicit/Safety factor', 'Explicit/Stable increment estimate',
                    'Explicit/Linear bulk viscosity', 'Explicit/Quadratic bulk viscosity',
                    'Joint A/Penalty factor'],
    'reduced HHT': ['Time integration/Scheme', 'Time integration/HHT alpha', 'Time integration/Time step size',
                    'Body P/Number of normal modes', 'Reduction/Modal damping'],
    'reduced BDF': ['Time integration/Scheme', 'Multibody/Relative tolerance', 'Multibody/Absolute tolerance',
                    'Body P/Number of normal modes', 'Reduction/Modal damping'],
    'rigid BDF': ['Time integration/Scheme', 'Multibody/Relative tolerance', 'Multibody/Absolute tolerance'],
}


def read_parameters(path):
    """parameters.prm (deal.II's listing) as {'Sub/Entry': value}."""
    values, stack = {}, []
    for line in open(path):
        line = line.split('#', 1)[0].strip()
        if line.startswith('subsection '):
            stack.append(line[len('subsection '):].strip())
        elif line == 'end':
            stack.pop()
        elif line.startswith('set ') and '=' in line:
            key, value = line[4:].split('=', 1)
            values['/'.join(stack + [key.strip()])] = value.strip()
    return values


class StudyRun:
    """A finished run of the matrix as the report sees it."""

    def __init__(self, root, entry):
        self.__dict__.update(entry)
        self.folder = os.path.join(root, 'runs', self.name)
        self.h, self.info = read_run(self.folder)
        self.parameters = read_parameters(os.path.join(self.folder, 'parameters.prm'))
        self.stamp = json.load(open(os.path.join(self.folder, 'stamp.json')))

    def cpu_seconds(self):
        """The run's own CPU time (run_info.json), else the process's (stamp.json)."""
        return self.info.get('cpu_seconds', self.stamp.get('cpu_seconds'))

    @property
    def mesh(self):
        if self.degree is None:
            return ''
        return f'{self.elements_along} x Q{self.degree}'

    @property
    def label(self):
        return f'{self.method} {self.mesh}' if self.method.startswith('FE') else self.method


def fmt(x, digits=3):
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return '—'
    if isinstance(x, (int, np.integer)):
        return str(x)
    if x != 0 and (abs(x) < 1e-3 or abs(x) >= 1e5):
        return f'{x:.{digits - 1}e}'
    return f'{x:.{digits}g}' if abs(x) < 10 ** digits else f'{x:.0f}'


def table(header, rows):
    lines = ['| ' + ' | '.join(header) + ' |', '|' + '---|' * len(header)]
    lines += ['| ' + ' | '.join(str(c) for c in r) + ' |' for r in rows]
    return '\n'.join(lines) + '\n'


def rms_over_peak(h, ref, column):
    """RMS over time of (history - reference), relative to the reference's peak |value|, on
    the reference's output times; None where a run has no such column or it is all zero."""
    if column not in h or column not in ref or np.abs(ref[column]).max() == 0:
        return None
    t = ref['time']
    inside = t <= h['time'][-1] + 1e-12
    y = np.interp(t[inside], h['time'], h[column])
    return float(np.sqrt(np.mean((y - ref[column][inside]) ** 2)) / np.abs(ref[column]).max())


class Report:
    def __init__(self, root):
        self.root = root
        self.study = json.load(open(os.path.join(root, 'study.json')))
        self.runs = [StudyRun(root, e) for e in self.study['runs'] if e['status'] in ('ran', 'up to date')
                     and os.path.exists(os.path.join(root, 'runs', e['name'], 'stamp.json'))]
        self.long = [r for r in self.runs if r.group == 'long']
        self.short = [r for r in self.runs if r.group == 'short']
        fe = [r for r in self.long if r.method == 'FE HHT']
        self.reference = max(fe, key=lambda r: r.info['dofs']) if fe else None
        self.figures = os.path.join(root, 'figures')
        os.makedirs(self.figures, exist_ok=True)
        self.md = []
        self.findings = []

    def add(self, text):
        self.md.append(text)

    def finest(self, method, runs=None):
        c = [r for r in (runs or self.long) if r.method == method]
        return max(c, key=lambda r: r.info.get('dofs', r.info.get('velocities', 0))) if c else None

    def figure(self, fig, name, caption):
        fig.tight_layout()
        fig.savefig(os.path.join(self.figures, name), dpi=100)
        plt.close(fig)
        self.add(f'![{caption}](figures/{name})\n\n*{caption}*\n')

    # -----------------------------------------------------------------------------------------
    def header(self):
        s = self.study
        self.add('# The three-bar comparison study\n')
        self.add(f'Generated by `scripts/run_study.sh{" --quick" if s["quick"] else ""}'
                 + ''.join(f' --set "{x}"' for x in s['sets']) + '` from the runs in `runs/`: '
                 f'{len(self.runs)} of {len(s["runs"])} runs of the {"quick" if s["quick"] else "full"} '
                 'matrix. Every number and figure below is read from the runs\' history.csv, '
                 'run_info.json and parameters.prm.\n')
        missing = [e['name'] for e in s['runs'] if e['status'] == 'not made']
        if missing:
            self.add('**Runs not made (no up-to-date results; left out below):** '
                     + ', '.join(f'`{n}`' for n in missing) + '\n')
        if s['failed']:
            self.add('**Failed runs (left out below):**\n\n' + ''.join(
                f'- `{n}`: {m}\n' for n, m in s['failed'].items()))

    def meshes(self):
        self.add('## 1. Meshes\n')
        rows = {}
        for r in self.runs:
            if r.method.startswith('FE'):
                k = THESIS_MESH.get(r.elements_along)
                rows[(r.elements_along, r.degree)] = [
                    f'#{k}-{r.degree}' if k else '—', r.elements_along, f'Q{r.degree}', r.info['cells'],
                    r.info['dofs'] // 3, r.info['dofs']]
        self.add('Each bar a prism of 10 x 10 mm, one element across; hexahedra, nodes = DoFs / 3.\n')
        self.add(table(['thesis mesh', 'elements along each bar', 'element', 'cells', 'nodes', 'DoFs'],
                       [rows[k] for k in sorted(rows)]))
        mb = [r for r in self.runs if not r.method.startswith('FE')]
        if mb:
            self.add(table(['multibody run', 'bodies made from the mesh', 'velocities (frames + modal)',
                            'constraint equations kept / redundant'],
                           [[r.name, r.mesh, r.info.get('velocities', '—'),
                             f"{r.info.get('constraints', '—')} / {r.info.get('redundant_equations', '—')}"]
                            for r in mb]))

    def settings(self):
        self.add('## 2. Solver settings\n')
        rows = []
        for method, keys in SETTINGS.items():
            r = next((x for x in self.long if x.method == method), None)
            if r is None:
                continue
            rows.append([method, '; '.join(f'{k.split("/")[-1] if not k.startswith("Joint") else "joint penalty"}'
                                           f' = {r.parameters.get(k, "—")}' for k in keys),
                         r.info.get('integrator', '—'), r.info.get('linear_solver', '—')])
        self.add(table(['method', 'entries (parameters.prm)', 'integrator (run_info.json)', 'linear solver'], rows))

    def timing_table(self, runs, end):
        rows = []
        for r in runs:
            i = r.info
            rows.append([r.method + (' (restarted)' if r.stamp.get('restarted') else ''), r.mesh or '—',
                         i.get('dofs', '—'), fmt(float(r.h['time'][-1]), 3),
                         i.get('increments', '—'), i.get('newton_iterations', i.get('jacobians', '—')),
                         fmt(i['wall_seconds']), fmt(i.get('cpu_seconds')), fmt(r.stamp.get('cpu_seconds'))])
        return table(['method', 'mesh', 'DoFs', 'end time (s)', 'increments', 'Newton iterations (BDF: Jacobians)',
                      'wall (s)', 'CPU (s)', 'process CPU (s)'], rows) + (
            '\nwall and CPU: the solver\'s own account (run_info.json; multibody runs give no CPU time); '
            'process CPU: the whole process (set-up, meshing, reduction included), measured by the study; '
            'for a run continued from a checkpoint (restarted) only its last part. '
            f'{self.jobs_note()}\n')

    def jobs_note(self):
        jobs = sorted({r.stamp.get('jobs', 1) for r in self.runs})
        return (f'The runs were made with up to {" or ".join(map(str, jobs))} side by side on this machine; '
                'their times include that sharing.' if max(jobs) > 1 else 'The runs were made one after the other.')

    def tables_11_13(self):
        self.add('## 3. Computing times: Table 11 (0.25 s)\n')
        self.add(self.timing_table(self.long, 0.25))
        self.add('The thesis (Table 11, Abaqus beam models, its machine): '
                 + '; '.join(f'{k} {a}–{b} s CPU' for k, (a, b) in THESIS_TABLE_11.items()) + '.\n')
        self.add('## 4. Computing times of the short analysis: Table 13 (1 ms)\n')
        self.add(self.timing_table(self.short, 1e-3))
        self.add('The thesis (Table 13): '
                 + '; '.join(f'{k} {a}–{b} s CPU' for k, (a, b) in THESIS_TABLE_13.items()) + '.\n')
        rows = []
        for r in self.short:
            t = r.h['time']
            cells = []
            for st, s in WAVE_STATIONS:
                c = st + '_vm'
                cells.append(f'{r.h[c].max():.1f} / {1e6 * arrival_time(t, r.h[c]):.0f}' if c in r.h else '—')
            rows.append([r.label] + cells)
        self.add('Peak von Mises (MPa) / arrival of the front (us: first time above 1 % of the peak) '
                 'along P, s = 50 ... 350 mm from A:\n')
        self.add(table(['run'] + [f'{st} ({s} mm)' for st, s in WAVE_STATIONS], rows))

    # -----------------------------------------------------------------------------------------
    def compared(self):
        """The runs overlaid in the figures: the finest of each method."""
        return [r for r in (self.finest(m) for m in ['FE HHT', 'FE explicit', 'reduced HHT',
                                                       'reduced BDF', 'rigid BDF']) if r]

    def figures_long(self):
        self.add('## 5. Figures\n')
        runs = self.compared()
        styles = ['k-', 'C3--', 'C0-.', 'C2:', 'C1-']
        fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
        for a, (c, label) in zip(ax, [('W_ext', 'W_e'), ('E_kin', 'E_k'), ('E_int', 'E_i')]):
            for r, st in zip(runs, styles):
                a.plot(r.h['time'], r.h[c], st, lw=1, label=r.label)
            a.set_ylabel(f'{label} (mJ)')
            a.grid(alpha=0.3)
        ax[0].legend(fontsize=8)
        ax[-1].set_xlabel('time (s)')
        self.figure(fig, 'energies.png', 'Work of the moment W_e, kinetic energy E_k and strain energy E_i '
                    '(thesis figs. 10-12, 42)')
        for p in PROBES:
            fig, ax = plt.subplots(2, 2, figsize=(9, 6), sharex=True)
            for a, (c, label) in zip(ax.flat, [('ux', 'u_x (mm)'), ('uy', 'u_y (mm)'), ('vx', 'v_x (mm/s)'),
                                               ('vy', 'v_y (mm/s)')]):
                for r, st in zip(runs, styles):
                    a.plot(r.h['time'], r.h[f'{p}_{c}'], st, lw=1, label=r.label)
                a.set_ylabel(f'{p} {label}')
                a.grid(alpha=0.3)
            ax[0, 0].legend(fontsize=7)
            for a in ax[1]:
                a.set_xlabel('time (s)')
            self.figure(fig, f'kinematics_{p}.png', f'Displacement and velocity of {p} (thesis figs. 13-32)')
        flexible = [r for r in runs if 'P1_vm' in r.h]
        fig, ax = plt.subplots(3, 3, figsize=(11, 8), sharex=True)
        for a, s in zip(ax.flat, STATIONS):
            for r, st in zip(runs, styles):
                if r in flexible:
                    a.plot(r.h['time'], r.h[s + '_vm'], st, lw=0.8, label=r.label)
            a.set_title(s, fontsize=9)
            a.grid(alpha=0.3)
        ax[0, 0].legend(fontsize=6)
        for a in ax[:, 0]:
            a.set_ylabel('von Mises (MPa)')
        self.figure(fig, 'von_mises.png', 'von Mises stress at P1 ... L3, the largest over the section '
                    '(thesis figs. 33-41)')

    def figure_wave(self):
        if not self.short:
            return
        meshes = sorted({r.elements_along for r in self.short if r.method.startswith('FE')})
        fig, ax = plt.subplots(len(meshes), 1, figsize=(8, 3.5 * len(meshes)), sharex=True, squeeze=False)
        rom = next((r for r in self.short if not r.method.startswith('FE')), None)
        for a, n in zip(ax[:, 0], meshes):
            for r in [x for x in self.short if x.elements_along == n and x.method.startswith('FE')] + [rom]:
                if r is None:
                    continue
                ls = {'FE explicit': '-', 'FE HHT': '--'}.get(r.method, ':')
                for st, color in zip(['P2', 'P1', 'P3'], ['C0', 'C1', 'C2']):
                    t, vm = r.h['time'], r.h[st + '_vm']
                    a.plot(1e6 * t, vm, color=color, ls=ls, lw=1, label=f'{st}, {r.label}')
                    ta = arrival_time(t, vm)
                    a.plot(1e6 * ta, np.interp(ta, t, vm), 'v', color=color, ms=6)
            a.set_ylabel('von Mises (MPa)')
            a.set_title(f'{n} x Q2 along each bar (triangles: arrival of the front, 1 % of the peak)', fontsize=9)
            a.grid(alpha=0.3)
            a.legend(fontsize=6, ncol=3)
        ax[-1, 0].set_xlabel('time (us)')
        self.figure(fig, 'stress_wave.png', 'von Mises at P2, P1, P3 over the short analysis (thesis fig. 44)')

    def differences(self):
        ref = self.reference
        if ref is None:
            return
        self.add('## 6. Differences between the methods\n')
        self.add(f'RMS over time of (history - reference), relative to the reference history\'s peak '
                 f'|value|; reference: the finest FE run, {ref.label} ({ref.info["dofs"]} DoFs). '
                 'Per group the largest over its histories.\n')
        groups = [('B, C displacement', [f'{p}_{c}' for p in 'BC' for c in ('ux', 'uy')]),
                  ('B, C velocity', [f'{p}_{c}' for p in 'BC' for c in ('vx', 'vy')]),
                  ('P1, Q1, L1 displacement', [f'{p}_{c}' for p in ('P1', 'Q1', 'L1') for c in ('ux', 'uy')]),
                  ('P1, Q1, L1 velocity', [f'{p}_{c}' for p in ('P1', 'Q1', 'L1') for c in ('vx', 'vy')]),
                  ('chord deflections', ['P1_defl', 'Q1_defl', 'L1_defl']),
                  ('von Mises P1 ... L3', [s + '_vm' for s in STATIONS]),
                  ('E_kin', ['E_kin']), ('E_int', ['E_int'])]
        self.difference = {}
        rows = []
        for r in self.long:
            if r is ref:
                continue
            row = [r.label]
            for g, cols in groups:
                v = [x for x in (rms_over_peak(r.h, ref.h, c) for c in cols) if x is not None]
                self.difference[(r.name, g)] = max(v) if v else None
                row.append(fmt(self.difference[(r.name, g)]))
            rows.append(row)
        self.add(table(['run'] + [g for g, _ in groups], rows))
        main = [r for r in self.compared() if r is not ref]
        cols = [f'{p}_{c}' for p in PROBES for c in ('ux', 'uy', 'vx', 'vy')] + \
            [p + '_defl' for p in ('P1', 'Q1', 'L1')] + [s + '_vm' for s in STATIONS] + ['E_kin', 'E_int']
        self.add('Every history, for the finest run of each method:\n')
        self.add(table(['history'] + [r.label for r in main],
                       [[c] + [fmt(rms_over_peak(r.h, ref.h, c)) for r in main] for c in cols]))

    def convergence(self):
        fe = [r for r in self.long if r.method.startswith('FE')]
        if not fe:
            return
        self.add('## 7. Convergence with the mesh\n')
        rows = []
        for r in sorted(fe, key=lambda r: (r.method, r.degree, r.elements_along)):
            rows.append([r.method, r.mesh, r.info['dofs'], f'{crank_angle(r.h)[-1]:.2f}']
                        + [f'{r.h[s + "_vm"].max():.1f}' for s in ('P1', 'Q1', 'L1')]
                        + [f'{np.abs(r.h[s + "_defl"]).max():.2f}' for s in ('P1', 'Q1', 'L1')])
        self.add(table(['method', 'mesh', 'DoFs', 'crank at the end (deg)', 'peak vM P1 (MPa)', 'Q1', 'L1',
                        'peak abs defl P1 (mm)', 'Q1', 'L1'], rows))
        fig, ax = plt.subplots(1, 2, figsize=(10, 4))
        for method, marker in [('FE HHT', 'o-'), ('FE explicit', 's--')]:
            for d in (1, 2):
                rs = sorted([r for r in fe if r.method == method and r.degree == d], key=lambda r: r.info['dofs'])
                if not rs:
                    continue
                x = [r.info['dofs'] for r in rs]
                ax[0].semilogx(x, [r.h['P1_vm'].max() for r in rs], marker, label=f'{method} Q{d}')
                ax[1].semilogx(x, [np.abs(r.h['P1_defl']).max() for r in rs], marker, label=f'{method} Q{d}')
        ax[0].set_ylabel('peak von Mises at P1 (MPa)')
        ax[1].set_ylabel('peak chord deflection of P1 (mm)')
        for a in ax:
            a.set_xlabel('DoFs')
            a.grid(alpha=0.3)
            a.legend(fontsize=8)
        self.figure(fig, 'convergence.png', 'Peak stress and deflection of P1 against the mesh')

    def paraview(self):
        info_path = os.path.join(self.figures, 'wave', 'render.json')
        if not os.path.exists(info_path):
            return
        info = json.load(open(info_path))
        self.add('## 8. The stress wave in ParaView\n')
        self.add(f'`scripts/paraview_wave.py` on `{info["run"]}`: warped by the displacement x '
                 f'{fmt(info["warp_scale"])}, coloured by von Mises on the fixed range '
                 f'{fmt(info["range"][0])} ... {fmt(info["range"][1])} MPa ({info["range_source"]}); '
                 f'{len(info["frames"])} frames from {fmt(1e6 * info["times"][0])} to '
                 f'{fmt(1e6 * info["times"][-1])} us. Open `figures/wave/wave.pvsm` in ParaView '
                 '(File > Load State) for the same view.\n')
        self.add(f'![the stress wave along P](figures/wave/{info["animation"]})\n')
        self.add(''.join(f'![t = {1e6 * t:.0f} us](figures/wave/{f}) ' for f, t in
                         list(zip(info['frames'], info['times']))[::max(1, len(info['frames']) // 4)]) + '\n')

    # -----------------------------------------------------------------------------------------
    def find(self):
        """Findings: each sentence built from numbers of the tables above."""
        say = self.findings.append
        ref = self.reference
        ex, hht = self.finest('FE explicit'), ref
        if ex and hht:
            e_ex = np.abs(ex.h['E_total']).max() / ex.h['W_ext'].max()
            e_hht = np.abs(hht.h['E_total']).max() / hht.h['W_ext'].max()
            say(f'Energy balance of the explicit run ({ex.label}): max |E_total| / max W_ext = {e_ex:.2e}, '
                f'against {e_hht:.2e} for {hht.label} (HHT\'s numerical dissipation); the explicit balance '
                + ('holds to 1e-3 of W_ext.' if e_ex < 1e-3 else 'does not hold to 1e-3 of W_ext.'))
            ratio = ex.cpu_seconds() / max(hht.cpu_seconds(), 1e-9)
            lo = THESIS_TABLE_11['Abaqus/Explicit'][0] / THESIS_TABLE_11['Abaqus/Standard'][0]
            hi = THESIS_TABLE_11['Abaqus/Explicit'][1] / THESIS_TABLE_11['Abaqus/Standard'][1]
            same = [r for r in self.long if r.method == 'FE HHT' and r.mesh == ex.mesh]
            if same:
                ratio = ex.cpu_seconds() / max(same[0].cpu_seconds(), 1e-9)
                say(f'On {ex.mesh} the explicit run took {fmt(ex.cpu_seconds())} s CPU against '
                    f'{fmt(same[0].cpu_seconds())} s for HHT (ratio {ratio:.2f}); the ends of the thesis\' '
                    f'Table 11 ranges give explicit/implicit CPU ratios of {lo:.1f} and {hi:.1f}, so ours '
                    + ('agrees that explicit is the more expensive over 0.25 s.' if ratio > 1 else
                       'contradicts it: here explicit is the cheaper over 0.25 s.'))
        for name in ('rom_hht', 'rom_bdf', 'hybrid_hht'):
            r = next((x for x in self.long if x.name == name), None)
            if r is None or ref is None:
                continue
            d = self.difference.get((r.name, 'B, C displacement'))
            t = ref.h['time']
            a_ref, a_r = crank_angle(ref.h), np.interp(t, r.h['time'], crank_angle(r.h))
            early, late = t <= t[-1] / 2, t > t[-1] / 2
            e1, e2 = np.abs(a_r - a_ref)[early].max(), np.abs(a_r - a_ref)[late].max()
            say(f'Drift of the {r.method} model against {ref.label}: the crank angle differs by {e1:.3f} deg '
                f'at most in the first half and {e2:.3f} deg in the second half of the run, and B, C '
                f'differ by {fmt(d)} of their peak (RMS); the drift '
                + (f'grows with time (x{e2 / max(e1, 1e-12):.1f}), as the thesis found.' if e2 > e1 else
                   'does not grow with time, unlike the thesis\' finding.'))
        rom = next((x for x in self.short if not x.method.startswith('FE')), None)
        fe_wave = self.finest('FE explicit', self.short)
        if rom and fe_wave:
            a_fe = [arrival_time(fe_wave.h['time'], fe_wave.h[s + '_vm']) for s, _ in WAVE_STATIONS]
            a_rom = [arrival_time(rom.h['time'], rom.h[s + '_vm']) for s in ('P2', 'P1', 'P3')]
            v = front_speed([s for _, s in WAVE_STATIONS], a_fe)
            p3 = dict(zip([s for s, _ in WAVE_STATIONS], a_fe))['P3']
            say(f'The stress wave: in {fe_wave.label} the front reaches P3 (300 mm) after {1e6 * p3:.0f} us '
                f'(front speed {v:.0f} m/s); in the {rom.method} model P3 passes 1 % of its peak after '
                f'{1e6 * a_rom[2]:.0f} us and P2, P1, P3 within {1e6 * (max(a_rom) - min(a_rom)):.0f} us of '
                'each other: '
                + ('the reduced model does not see the wave (its modes respond all along the bar at once), '
                   'as the thesis found.' if a_rom[2] < 0.5 * p3 else
                   'the reduced model shows a delay like the front\'s, contradicting the thesis.'))
        fe_short = [r for r in self.short if r.method.startswith('FE')]
        ex_s = [r for r in fe_short if r.method == 'FE explicit']
        for e in ex_s:
            h = next((r for r in fe_short if r.method == 'FE HHT' and r.mesh == e.mesh), None)
            if h is None:
                continue
            per_e = e.cpu_seconds() / float(e.h['time'][-1])
            per_h = h.cpu_seconds() / float(h.h['time'][-1])
            say(f'Short analysis on {e.mesh}: explicit {fmt(e.cpu_seconds())} s CPU for '
                f'{fmt(1e6 * e.h["time"][-1])} us, HHT at dt = 1e-7 {fmt(h.cpu_seconds())} s for '
                f'{fmt(1e6 * h.h["time"][-1])} us: HHT costs {per_h / per_e:.0f}x more per simulated time '
                f'(thesis Table 13: {THESIS_TABLE_13["Abaqus/Standard"][0] / THESIS_TABLE_13["Abaqus/Explicit"][0]:.0f}x '
                'to ' f'{THESIS_TABLE_13["Abaqus/Standard"][1] / THESIS_TABLE_13["Abaqus/Explicit"][1]:.0f}x), '
                + ('which confirms the thesis.' if per_h > per_e else 'which contradicts the thesis.'))
        q = [r for r in self.long if r.method == 'FE HHT']
        q1 = max([r for r in q if r.degree == 1], key=lambda r: r.info['dofs'], default=None)
        if q1 and ref and ref.degree == 2:
            say(f'Mesh: the finest Q1 run ({q1.mesh}) has peak von Mises {q1.h["P1_vm"].max():.1f} MPa at P1 '
                f'against {ref.h["P1_vm"].max():.1f} MPa on {ref.mesh} '
                f'({100 * (q1.h["P1_vm"].max() / ref.h["P1_vm"].max() - 1):+.0f} %): one Q1 element across locks '
                'in bending.')
        if self.findings:
            self.add('## 9. Findings\n')
            self.add(''.join(f'- {s}\n' for s in self.findings))

    def write(self):
        self.header()
        if self.long:
            self.meshes()
            self.settings()
            self.tables_11_13()
            self.figures_long()
            self.figure_wave()
            self.differences()
            self.convergence()
            self.paraview()
            self.find()
        text = '\n'.join(self.md)
        with open(os.path.join(self.root, 'report.md.tmp'), 'w') as f:
            f.write(text)
        os.replace(os.path.join(self.root, 'report.md.tmp'), os.path.join(self.root, 'report.md'))
        with open(os.path.join(self.root, 'report.html.tmp'), 'w') as f:
            f.write(to_html(text))
        os.replace(os.path.join(self.root, 'report.html.tmp'), os.path.join(self.root, 'report.html'))


def to_html(text):
    import markdown  # Debian's python3-markdown (scripts/setup.sh)
    body = markdown.markdown(text, extensions=['tables'])
    return ('<!DOCTYPE html>\n<html><head><meta charset="utf-8"><title>The three-bar comparison study</title>'
            '<style>body{font-family:sans-serif;max-width:70em;margin:auto}table{border-collapse:collapse}'
            'td,th{border:1px solid #bbb;padding:2px 6px;font-size:90%}img{max-width:100%}</style></head>'
            f'<body>\n{body}\n</body></html>\n')


def write(root):
    Report(root).write()


if __name__ == '__main__':
    write(sys.argv[1])
