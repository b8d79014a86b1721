"""Bad input: each case must end with a non-zero exit, a message that names the file and the
entry at fault, and no crash (no abort, no stack trace). Inputs are the example cantilever with
one mistake, made by --set or by editing a copy."""
import os
import shutil
import subprocess
import sys

FLEXMBD, SOURCE = sys.argv[1], sys.argv[2]
work = os.path.abspath('input_errors_work')
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
base = os.path.join(SOURCE, 'prm', 'cantilever_dynamic.prm')
spin_up = os.path.join(SOURCE, 'prm', 'spin_up.prm')
text = open(base).read().replace('../meshes/bar.geo', os.path.join(SOURCE, 'meshes', 'bar.geo'))


def variant(name, old, new):
    path = os.path.join(work, name + '.prm')
    assert old in text, old
    open(path, 'w').write(text.replace(old, new))
    return path


bad_table = os.path.join(work, 'bad_table.csv')
open(bad_table, 'w').write('time, value\n0, 0\n0.01, abc\n')
decreasing_table = os.path.join(work, 'decreasing.csv')
open(decreasing_table, 'w').write('0, 0\n0.02, 1\n0.01, 2\n')

cases = [
    # (name, input file, extra arguments, expected exit code, substrings of the message)
    ('unknown entry', variant('unknown_entry', "set Young's modulus = 70000", 'set Youngs modulus = 70000'),
     [], 2, ['unknown_entry.prm', 'Youngs modulus']),
    ('misspelled subsection', variant('bad_subsection', 'subsection Discretization', 'subsection Discretisation'),
     [], 2, ['bad_subsection.prm', 'Discretisation']),
    ('negative density', base, ['--set', 'Body BAR/Density=-7.8e-9'], 2,
     ['cantilever_dynamic.prm', 'Body BAR/Density=-7.8e-9', 'does not fit', '0...MAX_DOUBLE']),
    ('zero density', base, ['--set', 'Body BAR/Density=0'], 2,
     ['cantilever_dynamic.prm', 'Body BAR', 'Density must be > 0', '(got 0)']),
    ('negative modulus', base, ['--set', "Body BAR/Young's modulus=-70000"], 2,
     ["Body BAR/Young's modulus=-70000", 'does not fit']),
    ('negative modulus in the file', variant('negative_modulus', "set Young's modulus = 70000", "set Young's modulus = -70000"),
     [], 2, ['negative_modulus.prm', "Young's modulus", '-70000', 'does not match']),
    ('Poisson ratio of 0.5', base, ['--set', "Body BAR/Poisson's ratio=0.5"], 2,
     ['Body BAR', "Poisson's ratio"]),
    ('vector with two components', base, ['--set', 'Probe TIP/Point=400, 0'], 2,
     ['Probe TIP/Point=400, 0', 'does not fit']),
    ('vector with text', base, ['--set', 'Load TIP/Vector=0, z, 0'], 2,
     ['Load TIP/Vector', 'does not fit']),
    ('unknown component', base, ['--set', 'Boundary condition CLAMP/Components=x, w'], 2,
     ['Boundary condition CLAMP/Components', 'does not fit']),
    ('NaN modulus', base, ['--set', "Body BAR/Young's modulus=nan"], 2,
     ["Body BAR/Young's modulus=nan", 'does not fit']),
    ('missing mesh file', base, ['--set', 'Mesh/Mesh file=no_such_mesh.msh'], 2,
     ['Mesh/Mesh file', 'no_such_mesh.msh', 'does not exist']),
    ('missing geometry file', base, ['--set', 'Mesh/Geometry file=nothing.geo'], 2,
     ['Mesh/Geometry file', 'nothing.geo', 'does not exist']),
    ('unknown body', variant('unknown_body', 'set Loads            = TIP', 'set Loads = TIP, G\nsubsection Load G\n  set Type = Gravity\n  set Body = BRA\nend'),
     [], 2, ['Load G/Body', "unknown body 'BRA'"]),
    ('unknown physical group', base, ['--set', 'Boundary condition CLAMP/Face=BAR_TOP'], 2,
     ['Boundary condition CLAMP/Face', "'BAR_TOP'", 'BAR_LEFT']),
    ('body of an unknown volume group', base, ['--set', 'Body BAR/Physical group=BEAM'], 2,
     ['Body BAR/Physical group', "'BEAM'"]),
    ('malformed amplitude table', variant('bad_table', 'set Type       = Smooth step\n  set Start time = 0\n  set End time   = 0.01',
                                          'set Type = Table\n  set Table file = ' + bad_table), [], 2,
     ['Amplitude UP/Table file', 'bad_table.csv', 'line 3', 'abc']),
    ('table times not increasing', variant('decreasing_table', 'set Type       = Smooth step\n  set Start time = 0\n  set End time   = 0.01',
                                           'set Type = Table\n  set Table file = ' + decreasing_table), [], 2,
     ['decreasing.csv', 'line 3', 'times must increase']),
    ('unknown amplitude', base, ['--set', 'Load TIP/Amplitude=RAMP'], 2,
     ['Load TIP/Amplitude', "unknown amplitude 'RAMP'"]),
    ('bad expression', base, ['--set', 'Boundary condition CLAMP/Values=0; 0'], 2,
     ['Boundary condition CLAMP/Values', 'three expressions']),
    ('probe outside the body', base, ['--set', 'Probe TIP/Point=500, 0, 0'], 2,
     ['Probe TIP', 'not inside any body']),
    ('unknown --set entry', base, ['--set', 'Time integration/End tme=1'], 2,
     ['--set', 'End tme']),
    ('missing input file', os.path.join(work, 'none.prm'), [], 2, ['none.prm', 'does not exist']),
    ('bad selection value', base, ['--set', 'Time integration/Scheme=Euler'], 2, ['Scheme', 'Euler']),
    ('diverging Newton', base, ['--set', 'Load TIP/Vector=0, -300, 0', '--set', 'Time integration/Time step size=0.02',
                                '--set', 'Newton/Maximum iterations=4', '--set', 'Time integration/Minimum increment=0.005'], 3,
     ['Newton did not converge', 'fell below the minimum increment', 'Time integration/Minimum increment']),
]

# Joint inputs: the three-bar model with one mistake each.
three_bar = os.path.join(SOURCE, 'prm', 'three_bar.prm')
coarse = ['--set', 'Mesh/Elements along=4']
wave = os.path.join(SOURCE, 'prm', 'three_bar_wave.prm')
reduction = os.path.join(SOURCE, 'prm', 'bar_reduction.prm')
cases += [
    ('joint naming a missing face', three_bar, coarse + ['--set', 'Joint B/Other face=Q_X'], 2,
     ['Joint B/Other face', "'Q_X'", 'Q_B']),
    ('joint on a face of an unknown body', three_bar, coarse + ['--set', 'Joint A/Face=R_A'], 2,
     ['Joint A/Face', "'R_A'"]),
    ('non-positive penalty factor', three_bar, coarse + ['--set', 'Joint C/Penalty factor=0'], 2,
     ['Joint C/Penalty factor must be > 0']),
    ('zero-length axis', three_bar, coarse + ['--set', 'Joint D/Axis=0, 0, 0'], 2,
     ['Joint D/Axis', 'zero length']),
    ('faces claimed by two joints with different axes', three_bar,
     coarse + ['--set', 'Joint D/Face=P_A', '--set', 'Joint D/Axis=0, 1, 0'], 2,
     ['Joint D', 'P_A', 'also used by Joint A']),
    ('joint faces that do not meet', three_bar, coarse + ['--set', 'Joint B/Other face=Q_C'], 2,
     ['Joint B', 'do not meet at one point']),
    ('moment without a direction', three_bar, coarse + ['--set', 'Load DRIVE/Vector=0, 0, 0'], 2,
     ['Load DRIVE/Vector', 'nonzero']),
    ('chord naming an unknown probe', three_bar, coarse + ['--set', 'Probe P1/Chord=A, X'], 2,
     ['Probe P1/Chord', "'X'"]),
    # Explicit central differences.
    ('explicit fixed increment above dt_crit', wave, coarse + ['--set', 'Explicit/Increment=Fixed',
                                                             '--set', 'Time integration/Time step size=1e-6'], 2,
     ['three_bar_wave.prm', 'Time integration/Time step size', 'exceeds the stable increment']),
    ('explicit at 1.5 dt_crit', wave, coarse + ['--set', 'Explicit/Safety factor=1.5', '--set', 'Output/Output interval=1e-5',
                                              '--set', 'Time integration/End time=2e-4'], 3,
     ['three_bar_wave.prm', 'energy balance is lost', 'unstable']),
    ('explicit with a Nitsche joint', wave, coarse + ['--set', 'Joint B/Enforcement=Nitsche'], 2,
     ['three_bar_wave.prm', 'Joint B/Enforcement', 'Nitsche', 'Penalty']),
    # Craig-Bampton reduction.
    ('reduction with more modes than DoFs', reduction, ['--set', 'Reduction/Number of normal modes=100000'], 2,
     ['bar_reduction.prm', 'Reduction/Number of normal modes', '100000']),
    ('reduction interface naming a missing face', reduction, ['--set', 'Reduction/Interfaces=BAR_LEFT, BAR_TOP'], 2,
     ['bar_reduction.prm', 'Reduction/Interfaces', "'BAR_TOP'"]),
    ('reduction with a bad modal damping', reduction, ['--set', 'Reduction/Modal damping=often'], 2,
     ['bar_reduction.prm', 'Reduction/Modal damping', 'often']),
    ('reduction of an unknown body', reduction, ['--set', 'Reduction/Body=ARM'], 2,
     ['Reduction/Body', "'ARM'"]),
    ('reduction interface on another body', three_bar, coarse + [
        '--set', 'Analysis=Reduction', '--set', 'Reduction/Body=P',
        '--set', 'Reduction/Interfaces=P_A, Q_B'], 2,
     ['three_bar.prm', 'Reduction/Interfaces', "'Q_B' is not on body P"]),
    ('negative safety factor', wave, coarse + ['--set', 'Explicit/Safety factor=-0.9'], 2,
     ['Safety factor', '-0.9']),
    ('zero safety factor', wave, coarse + ['--set', 'Explicit/Safety factor=0'], 2,
     ['three_bar_wave.prm', 'Explicit/Safety factor must be > 0']),
    ('misspelled force kernel', wave, coarse + ['--set', 'Explicit/Force kernel=AVX'], 2,
     ['three_bar_wave.prm', 'Explicit/Force kernel=AVX', 'does not fit']),
    ('renewal cost not a number', base, ['--set', 'Newton/Tangent update=Krylov', '--set',
                                          'Newton/Renewal cost=cheap'], 2,
     ['cantilever_dynamic.prm', 'Newton/Renewal cost', "'cheap'", 'Measured']),
    ('renewal cost negative', base, ['--set', 'Newton/Renewal cost=-3'], 2,
     ['cantilever_dynamic.prm', 'Newton/Renewal cost', "'-3'", 'positive']),
    ('spectral radius out of range', three_bar, coarse + ['--set', 'Time integration/Spectral radius=0.3'], 2,
     ['three_bar.prm', 'Time integration/Spectral radius must lie in [0.5, 1]']),
    ('spectral radius out of range, multibody', three_bar, coarse + ['--set', 'Analysis=Multibody',
                                                                    '--set', 'Time integration/Spectral radius=0.3'], 2,
     ['three_bar.prm', 'Time integration/Spectral radius must lie in [0.5, 1]']),
    ('unstable Newmark parameters', base, ['--set', 'Time integration/Scheme=Newmark', '--set', 'Time integration/Newmark beta=0.1'], 2,
     ['cantilever_dynamic.prm', 'Time integration/', 'Newmark beta', 'unconditional stability']),
]

# A force kernel the processor cannot run (where it cannot): exit 2 naming the entry.
cpu_flags = set()
for line in open('/proc/cpuinfo'):
    if line.startswith('flags'):
        cpu_flags = set(line.split(':', 1)[1].split())
        break
if 'avx512f' not in cpu_flags:
    cases.append(('force kernel the processor lacks', wave, coarse + ['--set', 'Explicit/Force kernel=AVX-512'], 2,
                  ['three_bar_wave.prm', 'Explicit/Force kernel', 'needs a processor with AVX-512F']))

# Multibody: the driven pendulum as a reduced body; a reduced-model file of it with only its
# hinge face as interface (reduced here first), a corrupt one and a missing one.
pendulum = os.path.join(SOURCE, 'prm', 'pendulum.prm')
left_rom = os.path.join(work, 'left_only.rom.h5')
subprocess.run([FLEXMBD, 'run', pendulum, '--set', 'Output directory=' + os.path.join(work, 'reduce_left'),
                '--set', 'Analysis=Reduction', '--set', 'Reduction/Body=BAR',
                '--set', 'Reduction/Interfaces=BAR_LEFT', '--set', 'Reduction/Number of normal modes=2',
                '--set', 'Reduction/Output file=' + left_rom], check=True, capture_output=True)
corrupt_rom = os.path.join(work, 'corrupt.rom.h5')
open(corrupt_rom, 'w').write('not an HDF5 file\n')
mb = ['--set', 'Analysis=Multibody', '--set', 'Time integration/Scheme=HHT']
cases += [
    ('multibody: missing reduced-model file', pendulum, mb + ['--set', 'Body BAR/Reduced model file=nothing.rom.h5'], 2,
     ['pendulum.prm', 'Body BAR/Reduced model file', 'nothing.rom.h5']),
    ('multibody: corrupt reduced-model file', pendulum, mb + ['--set', 'Body BAR/Reduced model file=' + corrupt_rom], 2,
     ['pendulum.prm', 'Body BAR/Reduced model file', 'corrupt.rom.h5']),
    ('multibody: joint on a face that is not an interface of the reduced body', pendulum,
     mb + ['--set', 'Body BAR/Reduced model file=' + left_rom, '--set', 'Joint HINGE/Face=BAR_RIGHT'], 2,
     ['pendulum.prm', 'Joint HINGE/Face', 'BAR_RIGHT is not an interface of the reduced body BAR', 'BAR_LEFT']),
    ('multibody: reduced-model file of another mesh', pendulum,
     mb + ['--set', 'Body BAR/Reduced model file=' + left_rom, '--set', 'Mesh/Elements along=4'], 2,
     ['pendulum.prm', 'Body BAR/Reduced model file', 'another mesh']),
    ('multibody: more modes than DoFs', pendulum, mb + ['--set', 'Body BAR/Number of normal modes=100000'], 2,
     ['pendulum.prm', 'Body BAR/Number of normal modes', '100000']),
    ('multibody: boundary conditions', base, mb, 2,
     ['cantilever_dynamic.prm', 'Boundary conditions are not available in the multibody analysis']),
    ('multibody: a traction load', three_bar, coarse + mb + ['--set', 'Load DRIVE/Type=Traction'], 2,
     ['three_bar.prm', 'Load DRIVE/Type', 'only Moment loads']),
    ('multibody: End time not a whole number of steps', pendulum, mb + ['--set', 'Time integration/End time=0.0101'], 2,
     ['pendulum.prm', 'Time integration', 'whole number of Time step sizes']),
    ('multibody: automatic increments with HHT', pendulum, mb + ['--set', 'Time integration/Automatic increments=true'], 2,
     ['pendulum.prm', 'Time integration/Automatic increments', 'fixed']),
    ('multibody: a transient scheme', pendulum, ['--set', 'Analysis=Multibody', '--set', 'Time integration/Scheme=Newmark'], 2,
     ['pendulum.prm', 'Time integration/Scheme = Newmark', 'HHT or BDF']),
    ('multibody: a redundant driver', os.path.join(SOURCE, 'prm', 'three_bar_rigid.prm'),
     mb + ['--set', 'Joint A/Driver amplitude=UP', '--set', 'Joint A/Driven rotation=1',
           '--set', 'Joint D/Driver amplitude=UP', '--set', 'Joint D/Driven rotation=1',
           '--set', 'Time integration/End time=0.001'], 2,
     ['three_bar_rigid.prm', 'Joint D/Driver amplitude', 'already fixed by the other joints']),
    ('transient: BDF', pendulum, ['--set', 'Time integration/Scheme=BDF'], 2,
     ['pendulum.prm', 'Scheme = BDF', 'Analysis = Multibody']),
    ('frequency with a Nitsche joint', three_bar, coarse + ['--set', 'Analysis=Frequency', '--set', 'Joint B/Enforcement=Nitsche'], 2,
     ['three_bar.prm', 'Frequency', 'Enforcement = Penalty']),
    ('analysis given the old way', base, ['--set', 'Time integration/Scheme=Multibody HHT'], 2,
     ['cantilever_dynamic.prm', 'Scheme', 'Analysis = Multibody']),
    ('unknown analysis', base, ['--set', 'Analysis=Modal'], 2, ['Analysis', 'Modal']),
    ('output folder that cannot be created', base, ['--set', 'Output directory=/proc/flexmbd_cannot'], 2,
     ['cantilever_dynamic.prm', 'Output directory', 'cannot create']),
    ('automatic increments with a minimum above the step', base,
     ['--set', 'Time integration/Automatic increments=true', '--set', 'Time integration/Minimum increment=1'], 2,
     ['cantilever_dynamic.prm', 'automatic increments need 0 < Minimum increment']),
]

# Mesh files: a .geo with a syntax error; meshes written by gmsh from bar.geo without the volume
# group, and without the face group the load names.
bad_geo = os.path.join(work, 'bad_syntax.geo')
open(bad_geo, 'w').write('Point(1) = {0, 0, 0;\n')
bar_geo = open(os.path.join(SOURCE, 'meshes', 'bar.geo')).read()


def gmsh_mesh(name, drop):
    """bar.geo (4 elements along) without the physical group line starting with @p drop."""
    geo, msh = os.path.join(work, name + '.geo'), os.path.join(work, name + '.msh')
    lines = [l for l in bar_geo.splitlines() if not l.startswith(drop)]
    assert len(lines) == len(bar_geo.splitlines()) - 1, drop
    open(geo, 'w').write('\n'.join(lines) + '\n')
    subprocess.run(['gmsh', '-3', '-v', '1', '-setnumber', 'n_along', '4', geo, '-o', msh],
                   check=True, capture_output=True)
    return msh


no_volume_msh = gmsh_mesh('no_volume_group', 'Physical Volume("BAR"')
no_face_msh = gmsh_mesh('no_right_face', 'Physical Surface("BAR_RIGHT"')
empty_table = os.path.join(work, 'empty.csv')
open(empty_table, 'w').write('# time, value\n')
nan_table = os.path.join(work, 'nan_table.csv')
open(nan_table, 'w').write('time, value\n0, 0\n0.01, nan\n')
a_file = os.path.join(work, 'a_regular_file')
open(a_file, 'w').write('not a folder\n')
c4 = ['--set', 'Mesh/Elements along=4']
up_ramp = 'set Type       = Smooth step\n  set Start time = 0\n  set End time   = 0.01'


def table(name, table_file):
    return variant(name, up_ramp, 'set Type = Table\n  set Table file = ' + table_file)


def refused_by_pattern(name, entry_value, prm=base, extra=c4):
    """--set ENTRY=VALUE that the entry's pattern refuses: the message quotes both."""
    return (name, prm, extra + ['--set', entry_value], 2,
            [os.path.basename(prm), entry_value, 'does not fit'])


def function(expression, constants=''):
    return c4 + ['--set', 'Amplitude UP/Type=Function', '--set', 'Amplitude UP/Expression=' + expression,
                 '--set', 'Amplitude UP/Constants=' + constants]


cases += [
    ('.geo with a syntax error', base, ['--set', 'Mesh/Geometry file=' + bad_geo], 2,
     ['cantilever_dynamic.prm', 'Mesh/Geometry file', 'bad_syntax.geo', 'line 1', 'syntax error']),
    ('.msh without the volume group of the body', base, ['--set', 'Mesh/Mesh file=' + no_volume_msh], 2,
     ['cantilever_dynamic.prm', 'Mesh/Mesh file', 'no_volume_group.msh', 'no volume physical group',
      'BAR_LEFT (surface), BAR_RIGHT (surface)']),
    ('.msh without the face group a load names', base, ['--set', 'Mesh/Mesh file=' + no_face_msh], 2,
     ['cantilever_dynamic.prm', 'Load TIP/Face', "'BAR_RIGHT'", 'no_right_face.msh', '(it has: BAR_LEFT)']),
    ('neither a geometry nor a mesh file', base, ['--set', 'Mesh/Geometry file='], 2,
     ['cantilever_dynamic.prm', 'Mesh: give a Geometry file or a Mesh file']),
    ('missing amplitude table', table('missing_table', os.path.join(work, 'no_such_table.csv')), c4, 2,
     ['missing_table.prm', 'Amplitude UP/Table file', 'cannot open', 'no_such_table.csv']),
    ('empty amplitude table', table('empty_table', empty_table), c4, 2,
     ['empty_table.prm', 'Amplitude UP/Table file', 'empty.csv', 'has no rows']),
    ('amplitude table with NaN', table('nan_table', nan_table), c4, 2,
     ['nan_table.prm', 'Amplitude UP/Table file', 'nan_table.csv', 'line 3', "'nan' is not a finite number"]),
    ('NaN modulus in the file', variant('nan_modulus', "set Young's modulus = 70000", "set Young's modulus = nan"),
     c4, 2, ['nan_modulus.prm', "Young's modulus", 'nan', 'does not match']),
    refused_by_pattern('infinite vector component', 'Load TIP/Vector=0, inf, 0'),
    ('infinite vector component in the file', variant('inf_vector', 'set Vector    = 0, -1, 0', 'set Vector = 0, inf, 0'),
     c4, 2, ['inf_vector.prm', 'Vector', '0, inf, 0', 'does not match']),
    refused_by_pattern('NaN time step', 'Time integration/Time step size=nan'),
    refused_by_pattern('infinite end time', 'Time integration/End time=inf'),
    ('overflowing end time in the file', variant('huge_end_time', 'set End time       = 0.1', 'set End time = 1e999'),
     c4, 2, ['huge_end_time.prm', 'End time', '1e999', 'does not match']),
    refused_by_pattern('NaN penalty factor', 'Joint C/Penalty factor=nan', three_bar, coarse),
    ('NaN geometry parameter', base, c4 + ['--set', 'Mesh/Geometry parameters=L=nan, a=10, b=10'], 2,
     ['cantilever_dynamic.prm', 'Mesh/Geometry parameters', "'nan' is not a finite number"]),
    refused_by_pattern('negative time step', 'Time integration/Time step size=-1e-3'),
    ('zero time step', base, c4 + ['--set', 'Time integration/Time step size=0'], 2,
     ['cantilever_dynamic.prm', 'Time integration/Time step size must be > 0']),
    refused_by_pattern('negative end time', 'Time integration/End time=-0.1'),
    ('zero end time', base, c4 + ['--set', 'Time integration/End time=0'], 2,
     ['cantilever_dynamic.prm', 'Time integration/End time must be > 0']),
    ('no elements along', base, ['--set', 'Mesh/Elements along=0'], 2,
     ['cantilever_dynamic.prm', 'Mesh/Elements along=0', 'does not fit']),
    ('chord through one probe twice', base, c4 + ['--set', 'Probe TIP/Chord=MID, MID'], 2,
     ['cantilever_dynamic.prm', 'Probe TIP/Chord', 'names probe MID twice']),
    ('chord through coincident probes', base,
     c4 + ['--set', 'Probes=TIP, MID, HALF', '--set', 'Probe HALF/Point=200, 0, 0', '--set', 'Probe TIP/Chord=MID, HALF'], 2,
     ['cantilever_dynamic.prm', 'Probe TIP/Chord', 'MID and HALF are at the same point (200, 0, 0)', 'no direction']),
    ('chord naming one probe', base, c4 + ['--set', 'Probe TIP/Chord=MID'], 2,
     ['cantilever_dynamic.prm', 'Probe TIP/Chord', 'exactly two other probes (got 1)']),
    ('station outside the body', base, c4 + ['--set', 'Station HALF/Point=200, 50, 0'], 2,
     ['cantilever_dynamic.prm', 'Station HALF/Point', 'not inside any body']),
    ('station section reaching outside the body', base, c4 + ['--set', 'Station ROOT/Half width=50'], 2,
     ['cantilever_dynamic.prm', 'Station ROOT', 'not inside any body', 'Half width and Half height']),
    ('station with a zero axis', base, c4 + ['--set', 'Station ROOT/Axis=0, 0, 0'], 2,
     ['cantilever_dynamic.prm', 'Station ROOT', 'Axis and Up must be nonzero']),
    ('probe listed twice', base, c4 + ['--set', 'Probes=TIP, MID, TIP'], 2,
     ['cantilever_dynamic.prm', "'Probes' lists a name twice (TIP)"]),
    ('no bodies', base, c4 + ['--set', 'Bodies='], 2, ['cantilever_dynamic.prm', 'Bodies: list at least one body']),
    ('joint with Face = Other face', three_bar, coarse + ['--set', 'Joint B/Other face=P_B'], 2,
     ['three_bar.prm', 'Joint B', 'Face and Other face are the same face']),
    ('load on an unknown face', base, c4 + ['--set', 'Load TIP/Face=BAR_TOP'], 2,
     ['cantilever_dynamic.prm', 'Load TIP/Face', "'BAR_TOP'", 'BAR_LEFT, BAR_RIGHT']),
    ('load without a face', base, c4 + ['--set', 'Load TIP/Face='], 2,
     ['cantilever_dynamic.prm', 'Load TIP/Face: empty', 'BAR_LEFT, BAR_RIGHT']),
    ('sum amplitude without terms', base, c4 + ['--set', 'Amplitude PULSE/Terms='], 2,
     ['cantilever_dynamic.prm', 'Amplitude PULSE/Terms: empty']),
    ('output folder that is a regular file', base, c4 + ['--set', 'Output directory=' + a_file], 2,
     ['cantilever_dynamic.prm', 'Output directory', "'" + a_file + "' is a file, not a folder"]),
    ('output folder below a regular file', base, c4 + ['--set', 'Output directory=' + a_file + '/run'], 2,
     ['cantilever_dynamic.prm', 'Output directory', 'cannot create', 'is a file, not a folder']),
    ('function amplitude with a syntax error', base, function('0.5*(1-cos(2*pi*t/0.1)'), 2,
     ['cantilever_dynamic.prm', 'Amplitude UP/Expression', "'0.5*(1-cos(2*pi*t/0.1)'", 'Missing parenthesis']),
    ('function amplitude with an unknown variable', base, function('sin(2*pi*f*t)'), 2,
     ['cantilever_dynamic.prm', 'Amplitude UP/Expression', "'sin(2*pi*f*t)'", 'Unexpected token "f"']),
    ('function amplitude infinite at t = 0', base, function('1/t'), 2,
     ['cantilever_dynamic.prm', 'Amplitude UP/Expression', "'1/t' is not a finite number at t = 0"]),
    ('function amplitude without an expression', base, function(''), 2,
     ['cantilever_dynamic.prm', 'Amplitude UP/Expression: empty']),
    ('function amplitude with a bad constant', base, function('sin(2*pi*f0*t)', 'f0'), 2,
     ['cantilever_dynamic.prm', 'Amplitude UP/Constants', "expected name=value, got 'f0'"]),
    ('function amplitude with t as a constant', base, function('t', 't=1'), 2,
     ['cantilever_dynamic.prm', 'Amplitude UP/Constants', "'t' is the time"]),
    # A probe's rotating frame must name a driven joint.
    ('rotating frame of an unknown joint', spin_up, ['--set', 'Probe TIP/Rotating frame=HIB'], 2,
     ['spin_up.prm', 'Probe TIP/Rotating frame', "'HIB' is not a joint", 'Joints = HUB']),
    ('rotating frame of a joint without a driver', spin_up, ['--set', 'Joint HUB/Driver amplitude='], 2,
     ['spin_up.prm', 'Probe TIP/Rotating frame', 'Joint HUB has no motion driver']),
]

# Restarts: a checkpoint written by the coarse cantilever, continued with another mesh; a
# restart with no checkpoint; a restart of an analysis without a time loop.
subprocess.run([FLEXMBD, 'run', base, '--set', 'Output directory=' + os.path.join(work, 'out_checkpoint_of_another_model')]
               + c4 + ['--set', 'Time integration/End time=0.002'], check=True, capture_output=True)
cases += [
    ('checkpoint of another model', base, ['--set', 'Mesh/Elements along=6', '--set', 'Time integration/End time=0.002',
                                           '--restart'], 2,
     ['cantilever_dynamic.prm', '--restart', 'was written by another model', 'mesh is']),
    ('restart without a checkpoint', base, c4 + ['--restart'], 2,
     ['cantilever_dynamic.prm', '--restart', 'there is no checkpoint']),
    ('restart of a frequency analysis', base, c4 + ['--set', 'Analysis=Frequency', '--restart'], 2,
     ['cantilever_dynamic.prm', '--restart', 'no time loop']),
]

# Errors that only the solve finds (Newton, dt_crit, the eigen solver of a reduction, an
# unstable increment); every other case must be caught by --dry-run as well.
NEEDS_SOLVE = {'diverging Newton', 'explicit fixed increment above dt_crit', 'explicit at 1.5 dt_crit',
               'reduction with more modes than DoFs',
               'multibody: more modes than DoFs', 'checkpoint of another model', 'restart without a checkpoint',
               'restart of a frequency analysis', 'multibody: a redundant driver'}

failures = 0
checks = 0
for name, prm, extra, code, needles in cases:
    out_dir = os.path.join(work, 'out_' + name.replace(' ', '_'))
    cmd = [FLEXMBD, 'run', prm, '--set', 'Output directory=' + out_dir] + extra
    for dry in ([False] if name in NEEDS_SOLVE else [False, True]):
        p = subprocess.run(cmd + (['--dry-run'] if dry else []), capture_output=True, text=True, cwd=work)
        message = p.stderr.strip()
        ok = p.returncode == code and all(n in message for n in needles) and \
            'Stacktrace' not in message and 'Abort' not in message
        checks += 1
        label = name + (' (--dry-run)' if dry else '')
        print(('  ok    ' if ok else '  FAIL  ') + f'{label}: exit {p.returncode} (expected {code}): {message}')
        if not ok:
            failures += 1
            print('        expected to contain:', needles)

# A run that fails in the middle keeps what it wrote: history rows up to the failure.
for failed in ['diverging_Newton', 'explicit_at_1.5_dt_crit']:
    hist = os.path.join(work, 'out_' + failed, 'history.csv')
    rows = [l for l in open(hist) if not l.startswith('#')] if os.path.exists(hist) else []
    ok = len(rows) >= 2 and rows[0].startswith('time,') and all(
        len(r.split(',')) == len(rows[0].split(',')) for r in rows)
    print(('  ok    ' if ok else '  FAIL  ') + f'failed run ({failed}) kept history.csv with {len(rows) - 1} complete rows')
    failures += 0 if ok else 1
    checks += 1
# An input error leaves what an earlier run wrote into the same folder as it was: a short good
# run, then a bad input (through run and --dry-run) with the same Output directory.
keep = os.path.join(work, 'out_earlier_run')
good = [FLEXMBD, 'run', base, '--set', 'Output directory=' + keep] + c4 + \
    ['--set', 'Time integration/End time=0.003', '--set', 'Output/VTU interval=0']
subprocess.run(good, check=True, capture_output=True, cwd=work)
kept = {f: open(os.path.join(keep, f), 'rb').read() for f in ['history.csv', 'run_info.json', 'parameters.prm']}
for dry in [False, True]:
    p = subprocess.run(good + function('sin(t') + (['--dry-run'] if dry else []), capture_output=True, text=True, cwd=work)
    same = [f for f, b in kept.items() if os.path.exists(os.path.join(keep, f)) and
            open(os.path.join(keep, f), 'rb').read() == b]
    ok = p.returncode == 2 and 'Amplitude UP/Expression' in p.stderr and len(same) == len(kept)
    print(('  ok    ' if ok else '  FAIL  ') + 'an input error keeps the earlier run\'s files' +
          (' (--dry-run)' if dry else '') + f': exit {p.returncode}, unchanged: {", ".join(same)}')
    failures += 0 if ok else 1
    checks += 1
print(f'{checks - failures} passed, {failures} failed')
sys.exit(1 if failures else 0)
