"""Locked numbers: short runs of the main analysis paths compared, column by column, against
stored results (tests/regression/expected/CASE.csv), in the way of ASPECT's and deal.II's
output-comparison tests. The physics tests beside this one check against theory with bounds of
a percent or so; this one catches any change of results beyond round-off, e.g. from a
refactoring that was meant to change none.

Cases (1 to 3 s each in Release, 10 to 16 s together):
  fe_hht         prm/three_bar.prm, 8 Q2 per bar, 0.05 s (HHT, penalty joints)
  fe_explicit    prm/three_bar_explicit.prm, 8 Q2 per bar, 0.01 s (central differences)
  multibody_hht  prm/three_bar_rom.prm (reduced bars), 8 Q2 per bar, 0.05 s
  multibody_bdf  the same with multibody BDF (IDA; SCHEME_SETS below), IDA tolerances 1e-11
  rigid_bdf      prm/three_bar_rigid.prm (rigid bars, BDF as the file chooses), 0.05 s, IDA
                 tolerances 1e-11
  frequency      prm/cantilever_frequencies.prm, its frequencies.csv, with the section made
                 10 x 12 mm: the file's square section has pairs of equal frequencies, whose
                 split of the effective mass between y and z is arbitrary
A case fails when
  - its column list differs from the stored one (a column missing, renamed, added or moved);
  - its number of rows differs, or a stored row's time (mode number) differs by more than
    1e-10 of the time range;
  - any stored value moves by more than max(TOL x R, FLOOR x M), R = max - min of that column
    over the whole run, M = the largest magnitude in the stored file among the columns of the
    same unit (lengths, velocities, stresses, angles, forces; energies with the N mm moments;
    masses; ...). FLOOR keeps columns that are zero up to round-off or drift (out-of-plane
    components of the planar three-bar, ground-joint motion in the multibody runs, E_total)
    from failing on noise: they must stay at that level.
  TOL, FLOOR (TOLERANCES below):
    implicit FE, multibody HHT, frequencies: 1e-7, 1e-9; joint forces 1e-6, 1e-9 (a penalty
                                             force is kappa times a gap, a small difference
                                             of large face displacements)
    explicit FE:                             1e-6, 1e-9
    multibody BDF (rom and rigid):           1e-6, 1e-7; joint reactions (F, Mtilt: Lagrange
                                             multipliers, which IDA's error test leaves out)
                                             1e-4, 1e-4
  Set by perturbing the input at round-off level (Young's modulus or density of bar P or Q
  changed in the 15th digit, three variants), which moved every value by at most 0.12 of its
  bound (FE and multibody HHT by < 2e-8 R, round-off-zero columns by < 1e-10 M, explicit by
  < 0.005 of the bound; BDF by <= 1.2e-7 R, the adaptive step sequence turning round-off into
  integration error, and its multipliers by ~5e-6 R; frequencies by < 1e-3 of the bound).
  A 0.5 % change of a stress peak fails by far: P1_vm of fe_hht (R ~ its peak) moved by 0.5 %
  deviates by ~5e-3 R, 5e4 times the bound (checked by editing a copy of expected/fe_hht.csv by
  hand; likewise swapped, renamed and removed columns, a wrong row count and a moved output
  time fail).
Every compared column's largest deviation is printed, relative to R and to the bound.
The stored files keep every k-th output row and the last (at most 20 rows), all columns, with
12 significant digits, plus the row count and each column's R over the whole run.

Regenerating (python3 locked_numbers.py FLEXMBD SOURCE_DIR --regenerate rewrites every
expected/*.csv from the given binary): only after a change that is MEANT to change results (a
fix, a new default, a changed model or output column), never to make a refactoring pass; look
at the printed deviations first, and give the reason for the new numbers in the commit that
carries the regenerated files. Use a Release build (scripts/setup.sh); the harness sets
OPENBLAS_NUM_THREADS=1."""
import os
import sys
import time
import numpy as np
from _harness import run, prm, failures, finish, SOURCE

# How a case chooses its analysis, in one place: the input format of that choice is going to
# change (a top-level `Analysis = Transient | Frequency | Reduction | Multibody`, with
# `Time integration/Scheme` then HHT | Newmark | Static | Central difference | BDF). The other
# cases run their .prm's own choice and pass no scheme.
SCHEME_SETS = {
    'multibody_bdf': ['Analysis=Multibody', 'Time integration/Scheme=BDF'],
}

# (TOL, FLOOR) by column kind, '*' for the rest; see the docstring.
TOLERANCES = {
    'implicit': {'*': (1e-7, 1e-9), 'force': (1e-6, 1e-9)},
    'explicit': {'*': (1e-6, 1e-9)},
    'bdf': {'*': (1e-6, 1e-7), 'force': (1e-4, 1e-4), 'moment': (1e-4, 1e-4)},
}

NO_VTU = ['Output/VTU interval=0']
COARSE = ['Mesh/Elements along=8']
TIGHT_IDA = ['Multibody/Relative tolerance=1e-11', 'Multibody/Absolute tolerance=1e-11']
CASES = [
    # name, input, overrides, output table, tolerances
    ('fe_hht', 'three_bar.prm', COARSE + ['Time integration/End time=0.05'] + NO_VTU,
     'history.csv', 'implicit'),
    ('fe_explicit', 'three_bar_explicit.prm',
     COARSE + ['Time integration/End time=0.01', 'Output/Output interval=5e-4'] + NO_VTU,
     'history.csv', 'explicit'),
    ('multibody_hht', 'three_bar_rom.prm', COARSE + ['Time integration/End time=0.05'] + NO_VTU,
     'history.csv', 'implicit'),
    ('multibody_bdf', 'three_bar_rom.prm',
     COARSE + ['Time integration/End time=0.05'] + NO_VTU + TIGHT_IDA + SCHEME_SETS['multibody_bdf'],
     'history.csv', 'bdf'),
    ('rigid_bdf', 'three_bar_rigid.prm', ['Time integration/End time=0.05'] + NO_VTU + TIGHT_IDA,
     'history.csv', 'bdf'),
    ('frequency', 'cantilever_frequencies.prm',
     ['Mesh/Geometry parameters=L=400, a=10, b=12', 'Frequency/Mode shape VTU=false'],
     'frequencies.csv', 'implicit'),
]
MAX_ROWS = 20
TIME_TOL = 1e-10  # of the range of the time (mode) column

# Column kinds by name ending; kinds of one unit share M (a history mixes mJ, mm, MPa, ...).
KINDS = [('length', ('_ux', '_uy', '_uz', '_defl', '_gap')), ('velocity', ('_vx', '_vy', '_vz')),
         ('stress', ('_vm',)), ('angle', ('_angle', '_tilt')), ('force', ('_Fx', '_Fy', '_Fz')),
         ('moment', ('_Mtilt',))]
UNIT_OF_KIND = {'moment': 'energy'}  # N mm = mJ


def kind(name):
    if name == 'W_ext' or name.startswith('E_'):
        return 'energy'
    if name.startswith('effective_mass_'):
        return 'mass'
    for k, endings in KINDS:
        if name.endswith(endings):
            return k
    return name  # a kind of its own (time, mode, frequency_Hz, omega_squared, ...)


def read_table(path):
    """'#' lines, one header row, numbers: (column names, rows x columns array, '#' lines)."""
    with open(path) as f:
        lines = f.read().splitlines()
    comments = [l for l in lines if l.startswith('#')]
    body = [l for l in lines if l.strip() and not l.startswith('#')]
    names = body[0].split(',')
    data = np.array([[float(x) for x in l.split(',')] for l in body[1:]]).reshape(-1, len(names))
    return names, data, comments


def expected_path(name):
    return os.path.join(SOURCE, 'tests', 'regression', 'expected', name + '.csv')


def kept_rows(n):
    stride = max(1, -(-(n - 1) // (MAX_ROWS - 1)))  # ceil((n - 1) / (MAX_ROWS - 1))
    rows = list(range(0, n, stride))
    return rows if rows[-1] == n - 1 else rows + [n - 1]


def regenerate(name, input_file, sets, table, names, data, comments):
    rows = kept_rows(len(data))
    version = [c for c in comments if c.startswith('# flexmbd')][:1]
    with open(expected_path(name), 'w') as f:
        f.write(f'# locked numbers (tests/regression/locked_numbers.py), case {name}: {table} of\n'
                f'# prm/{input_file} with ' + '; '.join(sets) + '\n')
        f.write(''.join(v + '\n' for v in version))
        f.write(f'# rows: {len(data)}\n')
        f.write('# range: ' + ','.join(f'{v:.12g}' for v in data.max(0) - data.min(0)) + '\n')
        f.write('row,' + ','.join(names) + '\n')
        for i in rows:
            f.write(f'{i},' + ','.join(f'{v:.12g}' for v in data[i]) + '\n')
    print(f'  wrote {expected_path(name)}: {len(rows)} of {len(data)} rows, {len(names)} columns')


def fail(what):
    print('  FAIL  ' + what)
    failures.append(what)


def compare(name, tolerances, names, data):
    exp_names, exp, comments = read_table(expected_path(name))
    n_rows = int([c for c in comments if c.startswith('# rows:')][0].split(':')[1])
    ranges = [float(x) for x in [c for c in comments if c.startswith('# range:')][0]
              .split(':')[1].split(',')]
    rows, exp_names, exp = exp[:, 0].astype(int), exp_names[1:], exp[:, 1:]
    if names != exp_names:
        missing = [c for c in exp_names if c not in names]
        new = [c for c in names if c not in exp_names]
        moved = [c for c in exp_names if c in names and names.index(c) != exp_names.index(c)]
        fail(f'{name}: columns differ from the stored ones: missing {missing}, new {new}, '
             f'moved {moved[:6]}{" ..." if len(moved) > 6 else ""}')
        return
    if len(data) != n_rows:
        fail(f'{name}: {len(data)} rows, stored {n_rows}')
        return
    act = data[rows]
    unit = lambda c: UNIT_OF_KIND.get(kind(c), kind(c))  # noqa: E731
    magnitude = {}
    for j, c in enumerate(names):
        magnitude[unit(c)] = max(magnitude.get(unit(c), 0.0), np.abs(exp[:, j]).max())
    worst_ratio, worst_column = 0.0, ''
    for j, c in enumerate(names):
        dev = np.abs(act[:, j] - exp[:, j])
        if j == 0:  # time (mode number)
            allowed, how = TIME_TOL * ranges[0], f'{TIME_TOL:g} R'
        else:
            tol, floor = tolerances.get(kind(c), tolerances['*'])
            allowed = max(tol * ranges[j], floor * magnitude[unit(c)])
            how = f'{tol:g} R' if tol * ranges[j] >= floor * magnitude[unit(c)] else f'{floor:g} M'
        k = int(np.argmax(dev))
        ratio = dev[k] / allowed if allowed > 0 else (0.0 if dev[k] == 0 else np.inf)
        if not np.isfinite(act[:, j]).all():
            ratio = np.inf
        line = (f'{name} {c}: max dev {dev[k]:.3g} = {dev[k] / ranges[j] if ranges[j] else 0:.2g} R '
                f'(R = {ranges[j]:.4g}; row {rows[k]}) = {ratio:.2g} x bound ({how} = {allowed:.3g})')
        if ratio <= 1:
            print('  ok    ' + line)
        else:
            fail(line)
        if ratio > worst_ratio:
            worst_ratio, worst_column = ratio, c
    print(f'  {name}: worst column {worst_column or "-"} at {worst_ratio:.2g} x its bound')


regen = '--regenerate' in sys.argv[3:]
for name, input_file, sets, table, tolerance_set in CASES:
    print(f'{name}: prm/{input_file} ' + ' '.join(f'--set "{s}"' for s in sets))
    start = time.time()
    run(prm(input_file), 'locked_' + name, sets)
    names, data, comments = read_table(os.path.join(os.getcwd(), 'regression_output',
                                                    'locked_' + name, table))
    print(f'  ran in {time.time() - start:.1f} s')
    if regen:
        regenerate(name, input_file, sets, table, names, data, comments)
    else:
        compare(name, TOLERANCES[tolerance_set], names, data)
finish()
