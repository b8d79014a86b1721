"""The three-bar (prm/three_bar.prm, HHT; the same with its four joints enforced by Nitsche's
method; prm/three_bar_explicit.prm, central differences; default mesh, 5265 DoFs) to
End time = 0.01 s on 2 MPI ranks (mpiexec -n 2) against 1 rank (a plain run, no launcher):

 - history.csv: the same times (bit for bit) and every other column within 1e-9 of the scale
   of its quantity, in all three runs (the joint forces differ by ~1e-10 of theirs, in the
   explicit run too, so a tighter bound would hold without margin). The scale of a column is that of its quantity
   family, the columns of one unit in the file's `# column units:` line: all lengths (probe
   displacements *_ux/*_uy/*_uz, *_defl, joint gaps), all velocities (*_vx/*_vy/*_vz), all
   forces (joint *_Fx/*_Fy/*_Fz), all moments (joint *_Mtilt, drive moments), all angles
   (joint *_angle, *_tilt, rad), all stresses (station *_vm) and all energies (W_ext, E_*);
   the scale is the largest |value| over the family's columns and all rows of the 1-rank run
   (for the moments also the applied moment, |Vector| of the inputs' Moment loads: the
   planar three-bar has no other moment column than the out-of-plane *_Mtilt, round-off of
   ~1e-9 N mm), and a column's difference is max over rows |value(2 ranks) - value(1 rank)| /
   that scale. So the out-of-plane columns (*_uz, *_Fz, *_tilt, *_Mtilt), pure round-off, are
   judged against the motion of their quantity, not against their own round-off range.
   With Nitsche's method the *_Fx/*_Fy/*_Fz columns are only the penalty part -kappa g_t of
   the joint reactions (~1e-3 of them; g_t ~ 2e-9 mm is a difference of face translations of
   ~5 mm, so these columns carry ~6 significant digits): their scale is that of the joint
   reactions of the penalty run of the same mechanism (the HHT case). Printed per family: the
   largest difference and its column; and the columns equal bit for bit (identically zero
   ones marked).
 - run_info.json of the 2-rank runs: mpi_ranks = 2, rank_owned_dofs adding up to the 1-rank
   dofs, both ranks owning DoFs and cells, the 1-rank number of cells; HHT: the same
   increments and Newton iterations (and cutbacks) as on 1 rank; explicit: the same
   increments.
 - VTU (Output/VTU interval = 5e-3: frames at 0, 5 and 10 ms): solution.pvd of the 2-rank run
   lists .pvtu files (the 1-rank one .vtu), the last .pvtu names one existing piece per rank;
   read back with VTK (vtkXMLPUnstructuredGridReader) it has the 1-rank .vtu's number of
   cells and the field "rank" (deal.II writes cell data as point data: constant over each
   cell's points) with the values {0, 1}, on as many VTU cells per rank as the rank owns
   (rank_owned_cells x degree^3 sub-cells); its displacement, velocity and von_mises equal the
   1-rank values within 1e-9 of each field's largest |value| plus one unit in the last place
   of the value in single precision: deal.II writes Float32, so two doubles that differ by
   1e-13 may still round to neighbouring floats (~6e-8 of the value apart; printed: how many
   values differ, by at most how many float steps). Points are matched by cell and
   coordinates (the cell's centroid and the point's position): a point on a cell boundary
   appears once per cell in both files, and von_mises differs between the cells that share a
   point, so each 2-rank point is compared with the 1-rank point of the same cell at the same
   place; every 1-rank point must have its 2-rank partner."""
import glob
import json
import os
import re
import shutil
import time

import numpy as np
from _harness import run, prm, check_below, check_close, finish, check


def column_units(output_dir):
    """The unit of each history column, from the `# column units:` provenance line."""
    path = os.path.join('regression_output', output_dir, 'history.csv')
    line = [l for l in open(path) if l.startswith('# column units:')][0]
    return dict(re.findall(r'(\S+) \[([^\]]+)\]', line.split(':', 1)[1]))


def run_info(output_dir):
    return json.load(open(os.path.join('regression_output', output_dir, 'run_info.json')))


def applied_moment(output_dir):
    """The largest |Vector| of the Moment loads in the run's effective parameters.prm."""
    text = open(os.path.join('regression_output', output_dir, 'parameters.prm')).read()
    largest = 0.0
    for block in re.findall(r'subsection Load \S+\n(.*?)\nend', text, re.S):
        entries = dict(re.findall(r'set (\w[\w ]*?)\s*=\s*([^#\n]*)', block))
        if entries.get('Type', '').strip() == 'Moment':
            largest = max(largest, float(np.linalg.norm([float(x) for x in entries['Vector'].split(',')])))
    return largest


def compare_histories(label, one, two, units, bound, floors):
    """Every column against its family's scale, at least floors[unit]; returns the columns
    equal bit for bit, the largest difference and the family scales."""
    check(f'{label}: same columns', list(one) == list(two), f'{sorted(set(one) ^ set(two))}')
    check(f'{label}: same rows ({len(one["time"])})', len(one['time']) == len(two['time']))
    check(f'{label}: times equal bit for bit', np.array_equal(one['time'], two['time']))
    missing = [c for c in one if c != 'time' and c not in units]
    check(f'{label}: every column has a unit', not missing, str(missing))
    families = {}
    for c in one:
        if c != 'time':
            families.setdefault(units.get(c, c), []).append(c)
    bitwise = []
    worst = (0.0, '')
    scales = {}
    for unit, columns in sorted(families.items()):
        scale = max([np.abs(one[c]).max() for c in columns] + [floors.get(unit, 0.0)])
        scales[unit] = scale
        diffs = {c: np.abs(two[c] - one[c]).max() / scale for c in columns}
        bitwise += [c + (' (0)' if not one[c].any() else '') for c in columns
                    if np.array_equal(one[c], two[c])]
        c = max(diffs, key=diffs.get)
        worst = max(worst, (diffs[c], c))
        check_below(f'{label}: [{unit}] ({len(columns)} columns, scale {scale:.4g}) '
                    f'max |2 ranks - 1 rank| / scale, at {c}', diffs[c], bound)
    return bitwise, worst, scales


def vtk_grid(path, parallel):
    import vtk
    r = vtk.vtkXMLPUnstructuredGridReader() if parallel else vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def array(data, name):
    from vtk.util.numpy_support import vtk_to_numpy
    a = data.GetArray(name)
    return None if a is None else vtk_to_numpy(a).reshape(a.GetNumberOfTuples(), -1).astype(float)


def points_by_cell(grid):
    """(cell centroid, point) keys, rounded to 1 nm, -> point index."""
    from vtk.util.numpy_support import vtk_to_numpy
    X = vtk_to_numpy(grid.GetPoints().GetData()).astype(float)
    conn = vtk_to_numpy(grid.GetCells().GetConnectivityArray())
    offsets = vtk_to_numpy(grid.GetCells().GetOffsetsArray())
    keys = {}
    for k in range(grid.GetNumberOfCells()):
        ids = conn[offsets[k]:offsets[k + 1]]
        centroid = tuple(np.round(X[ids].mean(axis=0), 6))
        for i in ids:
            keys[centroid + tuple(np.round(X[i], 6))] = i
    return keys


def compare_vtu(label, one_dir, two_dir, info2, degree=2):
    root1 = os.path.join('regression_output', one_dir)
    root2 = os.path.join('regression_output', two_dir)
    pvd1 = re.findall(r'file="([^"]+)"', open(os.path.join(root1, 'solution.pvd')).read())
    pvd2 = re.findall(r'file="([^"]+)"', open(os.path.join(root2, 'solution.pvd')).read())
    check(f'{label}: 2-rank solution.pvd lists {len(pvd2)} .pvtu frames, as many as the '
          f'1-rank one lists .vtu', len(pvd2) == len(pvd1) == 3 and
          all(f.endswith('.pvtu') for f in pvd2) and all(f.endswith('.vtu') for f in pvd1),
          f'{pvd2} / {pvd1}')
    last2 = os.path.join(root2, pvd2[-1])
    pieces = re.findall(r'<Piece Source="([^"]+)"', open(last2).read())
    check(f'{label}: the last .pvtu names one piece per rank',
          len(pieces) == 2 and all(os.path.exists(os.path.join(os.path.dirname(last2), p)) for p in pieces),
          str(pieces))
    g1 = vtk_grid(os.path.join(root1, pvd1[-1]), False)
    g2 = vtk_grid(last2, True)
    check_close(f'{label}: cells of the .pvtu / the 1-rank .vtu ({g1.GetNumberOfCells()})',
                g2.GetNumberOfCells(), g1.GetNumberOfCells(), 0.0)
    # deal.II writes cell data as point data, constant over each cell's points.
    from vtk.util.numpy_support import vtk_to_numpy
    ranks = array(g2.GetPointData(), 'rank')
    if ranks is None:
        check(f'{label}: field "rank" in the .pvtu', False)
    else:
        conn = vtk_to_numpy(g2.GetCells().GetConnectivityArray())
        offsets = vtk_to_numpy(g2.GetCells().GetOffsetsArray())
        per_cell = [np.unique(ranks[conn[offsets[k]:offsets[k + 1]], 0]) for k in range(g2.GetNumberOfCells())]
        check(f'{label}: field "rank" constant over each cell, with the values {{0, 1}}',
              all(len(r) == 1 for r in per_cell) and set(np.unique(ranks)) == {0.0, 1.0},
              str(np.unique(ranks)))
        cells = [sum(1 for r in per_cell if r[0] == k) for k in (0, 1)]
        owned = [n * degree ** 3 for n in info2['rank_owned_cells']]
        check(f'{label}: VTU cells per rank {cells} = rank_owned_cells x {degree}^3 {owned}', cells == owned)
    k1, k2 = points_by_cell(g1), points_by_cell(g2)
    unmatched = [k for k in k1 if k not in k2]
    check(f'{label}: every 1-rank (cell, point) of {len(k1)} has its 2-rank partner '
          f'(2 ranks: {len(k2)}; points in the files {g1.GetNumberOfPoints()} / {g2.GetNumberOfPoints()})',
          not unmatched and len(k1) == len(k2), f'{len(unmatched)} unmatched')
    common = [k for k in k2 if k in k1]
    i1 = np.array([k1[k] for k in common])
    i2 = np.array([k2[k] for k in common])
    data_type = g1.GetPointData().GetArray('displacement').GetDataTypeAsString()
    for name in ('displacement', 'velocity', 'von_mises'):
        a1, a2 = array(g1.GetPointData(), name), array(g2.GetPointData(), name)
        if a1 is None or a2 is None:
            check(f'{label}: point field {name} in both files', False)
            continue
        b1, b2 = a1[i1].ravel(), a2[i2].ravel()
        scale = np.abs(a1).max()
        step = np.spacing(np.maximum(np.abs(b1), np.abs(b2)).astype(np.float32)).astype(float)
        diff = np.abs(b2 - b1)
        beyond = np.maximum(diff - 1e-9 * scale, 0.0) / step  # float steps beyond 1e-9 max
        print(f'  {label}: {name}: {int((diff > 0).sum())} of {b1.size} values differ; '
              f'max |2 ranks - 1 rank| / max = {diff.max() / scale:.3g}; '
              f'{int((beyond > 0).sum())} differ by more than 1e-9 max, by at most {beyond.max():.3g} float step')
        check_below(f'{label}: {name} ({data_type}, max {scale:.4g}): float steps beyond 1e-9 max',
                    beyond.max(), 1.0)


# Fresh folders: no VTU piece of an earlier run may stand in for a missing one.
for folder in glob.glob(os.path.join('regression_output', 'mpi_three_bar_*')):
    shutil.rmtree(folder)
# VTU frames at 0, 5 and 10 ms (the inputs' VTU interval of 5e-3).
short = ['Time integration/End time=0.01', 'Output/VTU interval=5e-3']
nitsche = [f'Joint {j}/Enforcement=Nitsche' for j in 'ABCD']
penalty_scales = {}  # the family scales of the penalty HHT run (the first)
for label, input_file, extra, bound in (('HHT', 'three_bar.prm', [], 1e-9),
                                        ('explicit', 'three_bar_explicit.prm', [], 1e-9),
                                        ('HHT Nitsche', 'three_bar.prm', nitsche, 1e-9)):
    name = 'mpi_three_bar_' + label.lower().replace(' ', '_')
    timing = {}
    for ranks in (1, 2):
        t0 = time.time()
        history = run(prm(input_file), f'{name}_{ranks}', short + extra, ranks=ranks)
        timing[ranks] = time.time() - t0
        if ranks == 1:
            one = history
        else:
            two = history
    info1, info2 = run_info(f'{name}_1'), run_info(f'{name}_2')
    print(f'{label}: {info1["dofs"]} DoFs, {info1["increments"]} increments; wall '
          f'{timing[1]:.1f} s on 1 rank, {timing[2]:.1f} s on 2 ranks (mpiexec included)')
    floors = {'force*length': applied_moment(f'{name}_1')}
    if label == 'HHT Nitsche':
        floors['force'] = penalty_scales['force']
    print(f'  {label}: family scales at least {floors}')
    bitwise, worst, scales = compare_histories(label, one, two, column_units(f'{name}_1'), bound, floors)
    if label == 'HHT':
        penalty_scales = scales
    print(f'  {label}: largest difference {worst[0]:.3g} of its family\'s scale, at {worst[1]}')
    print(f'  {label}: columns equal bit for bit ({len(bitwise)} of {len(one) - 1}): '
          + (', '.join(bitwise) if bitwise else 'none'))

    check_close(f'{label}: run_info mpi_ranks (2-rank run)', info2.get('mpi_ranks', -1), 2, 0.0)
    check_close(f'{label}: run_info mpi_ranks (1-rank run)', info1.get('mpi_ranks', -1), 1, 0.0)
    owned = info2.get('rank_owned_dofs', [])
    print(f'  {label}: rank_owned_dofs {owned}, rank_owned_cells {info2.get("rank_owned_cells")}, '
          f'rank_ghost_dofs {info2.get("rank_ghost_dofs")}')
    check(f'{label}: rank_owned_dofs has 2 entries adding up to the 1-rank dofs ({info1["dofs"]})',
          len(owned) == 2 and sum(owned) == info1['dofs'] == info2['dofs'], str(owned))
    check(f'{label}: both ranks own DoFs and cells',
          len(owned) == 2 and min(owned) > 0 and min(info2.get('rank_owned_cells', [0])) > 0)
    check(f'{label}: run_info cells on 2 ranks = on 1 rank ({info1["cells"]})', info1['cells'] == info2['cells'],
          str(info2['cells']))
    keys = ['increments'] + (['newton_iterations', 'cutbacks'] if label.startswith('HHT') else [])
    for k in keys:
        check(f'{label}: {k} on 2 ranks = on 1 rank ({info1.get(k)})',
              k in info1 and info1.get(k) == info2.get(k), f'{info2.get(k)}')
    compare_vtu(label, f'{name}_1', f'{name}_2', info2)
finish()
