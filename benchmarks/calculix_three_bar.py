"""Benchmark (not a test): the flexible three-bar mechanism of doc/three_bar.md in CalculiX and
in flexmbd, one after the other, each with 2 threads, on the mesh and time axis the speed target
is set on: 16 quadratic hexahedra along each bar, 1 x 1 across the section, HHT alpha = -0.05,
fixed increments of 1e-4 s over 0.25 s (2,500 increments). The target is flexmbd at least 10x
faster than CalculiX.

Prints a Markdown table: program, elements, nodes / DoFs, increments, wall time, crank angle at
the end time (the chord AB from +x, atan2(400 + B_uy, B_ux) unwrapped, 90 deg at t = 0), and
the ratio of the wall times; then the largest crank-angle difference over the common output
times.

The CalculiX model (the same geometry, material, load and time axis as prm/three_bar.prm):
- Mesh: gmsh's linear hexahedra of meshes/three_bar.geo (n_along = 16, n_across = 1), made
  20-node by inserting the edge midpoints here (straight edges: the same nodes as gmsh -order 2
  with incomplete second-order elements). Elements C3D20: full 3x3x3 Gauss integration, the
  quadrature of flexmbd's Q2 cells and no hourglass modes in a section only one element thick
  (C3D20R, 2x2x2 points, has them there: ccx 2.20 stops with "solution seems to diverge" in
  the first increment).
- Material: *ELASTIC (E = 70000 MPa, nu = 0.29) with NLGEOM, i.e. St. Venant-Kirchhoff in
  Total Lagrangian form as in flexmbd; *DENSITY 7.8e-9 t/mm^3.
- Joints: each end face is a *RIGID BODY with its reference node at the joint point and its own
  rotational node (whose three "displacements" are the body's rotations). The two faces of a
  hinge (B: P_B-Q_B, C: Q_C-L_C) share one reference node (equal translations, exactly), and
  *EQUATIONs make their rotational nodes' DOFs 1 and 2 equal (equal rotations about x and y);
  DOF 3, the rotation about z, stays free. A and D fix the reference node (DOFs 1-3) and the
  rotational node's DOFs 1-2. flexmbd instead holds the faces' *mean* motion by penalty
  (a distributing coupling, the faces may warp); here the six faces are rigid.
  The rotational nodes are independent terms of the rigid bodies' nonlinear MPCs, so ccx
  reports "linear MPCs and nonlinear MPCs depend on each other" and decascades the MPCs again
  in every iteration (an *INFO, not an error). Fixing DOFs 1-2 of all six rotational nodes
  instead (a planar hinge, the same motion here) avoids that but took 40 % more Newton
  iterations and was not clearly faster.
- Load: *CLOAD 2e4 N mm on DOF 3 of P_A's rotational node, with an *AMPLITUDE table of the
  PULSE curve (smooth steps S(x) = 10x^3 - 15x^4 + 6x^5, source/loads/amplitude.cc) sampled
  every 1e-5 s over the two ramps.
- *DYNAMIC, DIRECT, ALPHA=-0.05, increment 1e-4 s; *NODE PRINT of B's reference node every
  10 increments (1e-3 s, flexmbd's history interval), no field output.
- Run with OMP_NUM_THREADS=2, CCX_NPROC_EQUATION_SOLVER=2, CCX_NPROC_STIFFNESS=2,
  CCX_NPROC_RESULTS=2 (SPOOLES' threaded factorization), OPENBLAS_NUM_THREADS=1; the wall time is
  the whole ccx process, timed here. On this small system SPOOLES' two threads were slower
  than one (--ccx-threads 1 shows by how much).

flexmbd runs prm/three_bar.prm with Mesh/Elements along = 16, Time step size = 1e-4, no VTU
frames, DEAL_II_NUM_THREADS=2 and OPENBLAS_NUM_THREADS=1. Its wall time in the table is
wall_seconds from run_info.json (the time integration); the whole process (mesh generation and
set-up included) is given beside it, and the ratio is given for both.

Needs gmsh (scripts/setup.sh) and CalculiX's ccx, which is not part of the normal set-up:
`FLEXMBD_BENCHMARK_PACKAGES=1 ./scripts/setup.sh` installs it (Debian 12 package calculix-ccx).

usage: /usr/bin/python3 benchmarks/calculix_three_bar.py build/flexmbd [output_root] [--end-time T]
           [--ccx-threads N] [--set "Sub/Entry=value"]...
  output_root: default output/benchmarks (writes calculix_three_bar/ and flexmbd_three_bar/)
  --end-time T: simulated time (s), default 0.25; e.g. 0.02 for a quick check (200 increments)
  --ccx-threads N: CalculiX's threads, default 2 (flexmbd always runs with 2)
  --set ENTRY: an entry for flexmbd's run (repeatable), e.g.
               --set "Newton/Tangent update=Krylov" (doc/benchmarks.md has the settings used)"""
import json
import os
import re
import shutil
import subprocess
import sys
import time

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, '..', 'scripts'))
from history import read_history  # noqa: E402

GEO = os.path.join(here, '..', 'meshes', 'three_bar.geo')
PRM = os.path.join(here, '..', 'prm', 'three_bar.prm')
N_ALONG, N_ACROSS = 16, 1
DT = 1e-4
OUTPUT_EVERY = 10                           # increments between CalculiX's printed rows
M0 = 2e4                                    # N mm, the driving moment about +z on P_A
E, NU, RHO = 70000.0, 0.29, 7.8e-9          # MPa, -, t/mm^3
JOINT_POINTS = {'A': (0.0, 0.0), 'B': (0.0, 400.0), 'C': (475.04675423, 468.77922139),
                'D': (250.0, 0.0)}
# joint -> its faces (one face: pinned to the ground)
JOINT_FACES = {'A': ['P_A'], 'B': ['P_B', 'Q_B'], 'C': ['Q_C', 'L_C'], 'D': ['L_D']}
THREADS = 2                                 # flexmbd's, and CalculiX's by default


# ---------------------------------------------------------------------------------------------
# Mesh
# ---------------------------------------------------------------------------------------------
def read_msh41(path):
    """Nodes {tag: (x, y, z)}, hexahedra [(volume group name, 8 node tags)] and
    {surface group name: [4 node tags per quadrilateral]} of an ASCII gmsh 4.1 file."""
    with open(path) as f:
        lines = [line.split() for line in f]
    i = 0
    names, entity_groups = {}, {}
    nodes, hexes, quads = {}, [], {}
    while i < len(lines):
        section = lines[i][0] if lines[i] else ''
        i += 1
        if section == '$PhysicalNames':
            for _ in range(int(lines[i][0])):
                i += 1
                dim, tag, name = lines[i][0], lines[i][1], ' '.join(lines[i][2:]).strip('"')
                names[(int(dim), int(tag))] = name
            i += 1
        elif section == '$Entities':
            counts = [int(x) for x in lines[i][:4]]
            i += 1
            for dim, count in enumerate(counts):
                for _ in range(count):
                    row = lines[i]
                    i += 1
                    first = 4 if dim == 0 else 7          # points: tag x y z; others: tag + box
                    n_phys = int(row[first])
                    entity_groups[(dim, int(row[0]))] = [int(t) for t in row[first + 1:first + 1 + n_phys]]
        elif section == '$Nodes':
            n_blocks = int(lines[i][0])
            i += 1
            for _ in range(n_blocks):
                n = int(lines[i][3])
                tags = [int(lines[i + 1 + k][0]) for k in range(n)]
                for k, tag in enumerate(tags):
                    nodes[tag] = tuple(float(x) for x in lines[i + 1 + n + k][:3])
                i += 1 + 2 * n
        elif section == '$Elements':
            n_blocks = int(lines[i][0])
            i += 1
            for _ in range(n_blocks):
                dim, entity, etype, n = (int(x) for x in lines[i][:4])
                rows = [[int(x) for x in lines[i + 1 + k][1:]] for k in range(n)]
                groups = [names[(dim, g)] for g in entity_groups.get((dim, entity), [])]
                if etype == 5:                            # 8-node hexahedron
                    hexes += [(groups[0], r) for r in rows]
                elif etype == 3:                          # 4-node quadrilateral
                    for g in groups:
                        quads.setdefault(g, []).extend(rows)
                i += 1 + n
    return nodes, hexes, quads


# C3D20 node order: corners 1-8 (gmsh's and Abaqus' 8-node order), then the midpoints of
# the edges 1-2, 2-3, 3-4, 4-1, 5-6, 6-7, 7-8, 8-5, 1-5, 2-6, 3-7, 4-8.
C3D20_EDGES = [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4),
               (0, 4), (1, 5), (2, 6), (3, 7)]


def quadratic_mesh(n_along, n_across, work):
    """Runs gmsh on meshes/three_bar.geo (linear hexahedra) and adds the edge midpoints.
    Returns coordinates (list, node i + 1 at index i), 20-node elements (node numbers),
    {bar: element numbers} and {face group: node numbers}."""
    msh = os.path.join(work, 'three_bar_linear.msh')
    subprocess.run(['gmsh', '-3', '-setnumber', 'n_along', str(n_along), '-setnumber', 'n_across',
                    str(n_across), GEO, '-o', msh], check=True, capture_output=True)
    nodes, hexes, quads = read_msh41(msh)
    number = {tag: k + 1 for k, tag in enumerate(sorted(nodes))}
    coords = [nodes[tag] for tag in sorted(nodes)]
    midpoints = {}

    def midpoint(a, b):
        key = (min(a, b), max(a, b))
        if key not in midpoints:
            coords.append(tuple(0.5 * (p + q) for p, q in zip(nodes[a], nodes[b])))
            midpoints[key] = len(coords)
        return midpoints[key]

    elements, bars = [], {}
    for bar, corners in hexes:
        elements.append([number[c] for c in corners] +
                        [midpoint(corners[a], corners[b]) for a, b in C3D20_EDGES])
        bars.setdefault(bar, []).append(len(elements))
    faces = {}
    for face, rows in quads.items():
        members = set()
        for q in rows:
            members.update(number[c] for c in q)
            members.update(midpoint(q[k], q[(k + 1) % 4]) for k in range(4))
        faces[face] = sorted(members)
    return coords, elements, bars, faces


# ---------------------------------------------------------------------------------------------
# CalculiX deck
# ---------------------------------------------------------------------------------------------
def smooth_step(x):
    x = min(max(x, 0.0), 1.0)
    return x ** 3 * (10.0 - 15.0 * x + 6.0 * x * x)


def pulse_samples(end_time, dt=1e-5):
    """(t, PULSE(t)) pairs: the two ramps sampled every dt, straight lines between them."""
    up = [k * dt for k in range(int(round(0.01 / dt)) + 1)]
    down = [0.10 + k * dt for k in range(int(round(0.01 / dt)) + 1)]
    times = [t for t in up + down if t <= end_time]
    if end_time > times[-1]:
        times.append(end_time)
    return [(t, smooth_step(t / 0.01) - smooth_step((t - 0.10) / 0.01)) for t in times]


def lines_of(values, per_line):
    return [', '.join(values[k:k + per_line]) for k in range(0, len(values), per_line)]


def write_deck(path, coords, elements, bars, faces, end_time):
    """The CalculiX input deck; returns the node number whose displacement is B's."""
    extra = len(coords)
    ref, rot = {}, {}
    out = ['** The three-bar mechanism of doc/three_bar.md (units mm, t, s), written by',
           '** benchmarks/calculix_three_bar.py.', '*HEADING', 'flexmbd three-bar benchmark',
           '*NODE, NSET=NALL']
    out += [f'{k + 1}, {x:.10g}, {y:.10g}, {z:.10g}' for k, (x, y, z) in enumerate(coords)]
    for joint, (x, y) in JOINT_POINTS.items():
        extra += 1
        ref[joint] = extra
        out.append(f'{extra}, {x:.10g}, {y:.10g}, 0')
        for face in JOINT_FACES[joint]:
            extra += 1
            rot[face] = extra
            out.append(f'{extra}, {x:.10g}, {y:.10g}, 0')
    out.append('*ELEMENT, TYPE=C3D20, ELSET=EALL')
    for k, e in enumerate(elements):
        numbers = [str(k + 1)] + [str(n) for n in e]
        out += [', '.join(numbers[:16]) + ',', ', '.join(numbers[16:])]
    for bar, numbers in bars.items():
        out.append(f'*ELSET, ELSET={bar}')
        out += lines_of([str(n) for n in numbers], 16)
    for face, numbers in faces.items():
        out.append(f'*NSET, NSET={face}')
        out += lines_of([str(n) for n in numbers], 16)
    out += ['*NSET, NSET=NB', str(ref['B'])]
    out += ['*MATERIAL, NAME=ALU', '*ELASTIC', f'{E:g}, {NU:g}', '*DENSITY', f'{RHO:g}',
            '*SOLID SECTION, ELSET=EALL, MATERIAL=ALU']
    # Joints: a rigid end face per bar; the faces of a hinge share the reference node, their
    # rotational nodes are tied about x and y.
    for joint, joint_faces in JOINT_FACES.items():
        for face in joint_faces:
            out.append(f'*RIGID BODY, NSET={face}, REF NODE={ref[joint]}, ROT NODE={rot[face]}')
    out.append('*EQUATION')
    for joint, joint_faces in JOINT_FACES.items():
        if len(joint_faces) == 2:
            a, b = (rot[f] for f in joint_faces)
            out += [f'2', f'{a}, 1, 1., {b}, 1, -1.', '2', f'{a}, 2, 1., {b}, 2, -1.']
    out.append('*BOUNDARY')
    for joint, joint_faces in JOINT_FACES.items():
        if len(joint_faces) == 1:
            out += [f'{ref[joint]}, 1, 3', f'{rot[joint_faces[0]]}, 1, 2']
    out.append('*AMPLITUDE, NAME=PULSE')
    out += lines_of([f'{t:.6g}, {a:.10g}' for t, a in pulse_samples(end_time)], 4)
    n_increments = int(round(end_time / DT))
    out += [f'*STEP, NLGEOM, INC={n_increments + 10}', '*DYNAMIC, DIRECT, ALPHA=-0.05',
            f'{DT:g}, {end_time:g}', '*CLOAD, AMPLITUDE=PULSE', f'{rot["P_A"]}, 3, {M0:g}',
            f'*NODE PRINT, NSET=NB, FREQUENCY={OUTPUT_EVERY}', 'U', '*END STEP']
    with open(path, 'w') as f:
        f.write('\n'.join(out) + '\n')
    return ref['B']


# ---------------------------------------------------------------------------------------------
# Runs
# ---------------------------------------------------------------------------------------------
def crank_angle(ux, uy):
    """The chord AB's angle from +x (deg), unwrapped; the first row is t = 0."""
    return np.degrees(np.unwrap(np.arctan2(400.0 + np.asarray(uy), np.asarray(ux))))


def read_dat_displacements(path, node):
    """(times, ux, uy) of a node from the 'displacements' blocks of a CalculiX .dat file,
    with t = 0 prepended."""
    times, ux, uy = [0.0], [0.0], [0.0]
    t = None
    with open(path) as f:
        for line in f:
            m = re.match(r'\s*displacements .* time\s+(\S+)', line)
            if m:
                t = float(m.group(1))
                continue
            parts = line.split()
            if t is not None and len(parts) == 4 and parts[0] == str(node):
                times.append(t)
                ux.append(float(parts[1]))
                uy.append(float(parts[2]))
                t = None
    return np.array(times), np.array(ux), np.array(uy)


def read_sta(path):
    """(increments, Newton iterations) of a CalculiX .sta file."""
    rows = [line.split() for line in open(path)]
    rows = [r for r in rows if len(r) == 7 and r[0].isdigit()]
    return len(rows), sum(int(r[3]) for r in rows)


def run_calculix(work, end_time, threads):
    coords, elements, bars, faces = quadratic_mesh(N_ALONG, N_ACROSS, work)
    deck = os.path.join(work, 'three_bar.inp')
    node_b = write_deck(deck, coords, elements, bars, faces, end_time)
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), CCX_NPROC_EQUATION_SOLVER=str(threads),
               CCX_NPROC_STIFFNESS=str(threads), CCX_NPROC_RESULTS=str(threads),
               OPENBLAS_NUM_THREADS='1')
    start = time.perf_counter()
    p = subprocess.run(['ccx', '-i', 'three_bar'], cwd=work, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - start
    with open(os.path.join(work, 'ccx.log'), 'w') as f:
        f.write(p.stdout + p.stderr)
    if p.returncode != 0 or 'ERROR' in p.stdout:
        raise SystemExit(f'ccx failed (see {os.path.join(work, "ccx.log")}):\n{p.stdout[-3000:]}{p.stderr}')
    equations = re.search(r'number of equations\s+(\d+)', p.stdout)
    t, ux, uy = read_dat_displacements(os.path.join(work, 'three_bar.dat'), node_b)
    increments, iterations = read_sta(os.path.join(work, 'three_bar.sta'))
    n_nodes = len(coords) + len(JOINT_POINTS) + sum(len(f) for f in JOINT_FACES.values())
    return {'program': f'CalculiX 2.20 (C3D20, rigid-face hinges), {threads} threads',
            'elements': len(elements),
            'size': f'{n_nodes} nodes / {equations.group(1) if equations else "?"} equations',
            'increments': increments, 'iterations': iterations, 'wall': wall, 'process_wall': wall,
            'time': t, 'crank': crank_angle(ux, uy)}


def run_flexmbd(executable, out, end_time, extra_sets=()):
    cmd = [executable, 'run', PRM, '--set', f'Output directory={out}',
           '--set', f'Mesh/Elements along={N_ALONG}', '--set', f'Mesh/Elements across={N_ACROSS}',
           '--set', f'Time integration/Time step size={DT:g}',
           '--set', f'Time integration/End time={end_time:g}', '--set', 'Output/VTU interval=0']
    for entry in extra_sets:
        cmd += ['--set', entry]
    env = dict(os.environ, DEAL_II_NUM_THREADS=str(THREADS), OPENBLAS_NUM_THREADS='1')
    start = time.perf_counter()
    p = subprocess.run(cmd, env=env, capture_output=True, text=True)
    process_wall = time.perf_counter() - start
    if p.returncode != 0:
        raise SystemExit('flexmbd failed:\n' + p.stdout[-3000:] + p.stderr)
    info = json.load(open(os.path.join(out, 'run_info.json')))
    h = read_history(os.path.join(out, 'history.csv'))
    return {'program': f'flexmbd (Q2, penalty face couplings), {THREADS} threads', 'elements': info['cells'],
            'size': f'{info["dofs"] // 3} nodes / {info["dofs"]} DoFs', 'increments': info['increments'],
            'iterations': info['newton_iterations'],
            'wall': info['wall_seconds'], 'process_wall': process_wall,
            'time': h['time'], 'crank': crank_angle(h['B_ux'], h['B_uy'])}


# ---------------------------------------------------------------------------------------------
# Table
# ---------------------------------------------------------------------------------------------
def print_table(ccx, fmb, end_time):
    print(f'Three-bar, {N_ALONG} x {N_ACROSS}x{N_ACROSS} quadratic hexahedra per bar, HHT alpha = -0.05, '
          f'dt = {DT:g} s, {end_time:g} s.\n')
    print('| program | elements | nodes / DoFs | increments | Newton iterations | wall s | process wall s | '
          f'crank at {end_time:g} s (deg) |')
    print('|---|---|---|---|---|---|---|---|')
    for r in (ccx, fmb):
        print(f'| {r["program"]} | {r["elements"]} | {r["size"]} | {r["increments"]} | {r["iterations"]} | '
              f'{r["wall"]:.2f} | {r["process_wall"]:.2f} | {r["crank"][-1]:.5f} |')
    print(f'| ratio CalculiX / flexmbd | | | | | {ccx["wall"] / fmb["wall"]:.1f} | '
          f'{ccx["process_wall"] / fmb["process_wall"]:.1f} | |')
    common = [k for k, t in enumerate(fmb['time']) if np.min(np.abs(ccx['time'] - t)) < 0.5 * DT]
    if common:
        c = np.interp(fmb['time'][common], ccx['time'], ccx['crank'])
        d = np.abs(c - fmb['crank'][common])
        k = int(np.argmax(d))
        turn = abs(fmb['crank'][-1] - fmb['crank'][0])
        print(f'\nCrank angle, CalculiX - flexmbd: {ccx["crank"][-1] - fmb["crank"][-1]:+.5f} deg at '
              f'{end_time:g} s ({100 * (ccx["crank"][-1] - fmb["crank"][-1]) / max(turn, 1e-12):+.3f} % of '
              f"flexmbd's rotation since t = 0, {turn:.3f} deg); largest |difference| over the "
              f'{len(common)} common output times: {d[k]:.5f} deg at t = {fmb["time"][common][k]:g} s.')
    print('\nwall s: CalculiX the whole ccx process; flexmbd run_info.json wall_seconds (time '
          'integration). process wall s: each whole process, set-up and mesh included.')


def main(argv):
    args = list(argv[1:])
    options = {'--end-time': 0.25, '--ccx-threads': THREADS}
    # --set ENTRY (repeatable): passed on to flexmbd (e.g. "Newton/Tangent update=Krylov").
    extra_sets = []
    while '--set' in args:
        k = args.index('--set')
        extra_sets.append(args[k + 1])
        del args[k:k + 2]
    for name in options:
        if name in args:
            k = args.index(name)
            options[name] = type(options[name])(args[k + 1])
            del args[k:k + 2]
    end_time = options['--end-time']
    if not args:
        raise SystemExit(__doc__.split('\n\n')[-1])
    executable = os.path.abspath(args[0])
    root = args[1] if len(args) > 1 else 'output/benchmarks'
    if shutil.which('ccx') is None:
        raise SystemExit('ccx not found: FLEXMBD_BENCHMARK_PACKAGES=1 ./scripts/setup.sh '
                         'installs calculix-ccx')
    work = os.path.join(root, 'calculix_three_bar')
    os.makedirs(work, exist_ok=True)
    ccx = run_calculix(work, end_time, options['--ccx-threads'])
    fmb = run_flexmbd(executable, os.path.join(root, 'flexmbd_three_bar'), end_time, extra_sets)
    print_table(ccx, fmb, end_time)


if __name__ == '__main__':
    main(sys.argv)
