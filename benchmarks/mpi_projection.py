"""Projection (not a measurement) of the FE three-bar's strong scaling to 16-256 MPI ranks, from
the per-rank work measured on one rank by benchmarks/mpi_scaling.py (its runs.json) and a
model of the exchanges; doc/parallel.md, "Scaling: measured and projected", explains it.

The model. The three bars are slender (400-480 mm long, 10 mm square), so METIS cuts them
into slices: a rank owns N/P DoFs and exchanges with two neighbours a ghost layer of one or two
node planes of the cross-section, whose size does not fall with P. With Q2 elements, n x n
across and L along each bar: a node plane has g = 3 (2n + 1)^2 DoFs, N = 9 (2L + 1)(2n + 1)^2,
and slices exist while P <= 3 L (one cell layer per rank); beyond that METIS must cut across
the section and the model no longer holds.

Explicit, per increment:
  compute      t_dof N / P                       (t_dof: ns per DoF per increment, 1 rank)
  couplings    t_c                               (every rank evaluates every joint and the
                                                  drive whole: does not fall with P)
  exchanges    6 (alpha + 2 x 8 g / bw)          (u and v ghosts, 3 compresses, the couplings'
                                                  ghosted u: 2 neighbours each)
  broadcast    (P - 1)(o + 8 g / bw)             (the couplings' DoFs are ghosts on every rank:
                                                  the owner of a joint face sends it to all)
  reductions   2 alpha_r ceil(log2 P)            (strain energy and inversion; the energies)
Implicit, per Newton iteration (its assembly, MUMPS and the centralized RHS of Amesos):
  assembly     a N / P + the same exchanges and broadcast, + f_t x the matrix compress
               (g rows x 190 entries x 12 bytes per neighbour)
  factorize    f x [T_f / P + ceil(log2 P) t_top], t_top = 12.7 g^3 / (R_f min(P, 4)):
               nested dissection of a slender bar leaves separators of one node plane (g);
               below the P subtrees, the log2 P top levels each eliminate a front of about
               3 g, shared by at most ~4 ranks usefully
  solve        T_s / P + 2 ceil(log2 P)(alpha + 8 g / bw + 12 g^2 / R_s)
               + 2 (P - 1) o + 2 x 8 N / bw      (Amesos gathers the RHS to rank 0 and
                                                  scatters the solution back)
  reductions   4 alpha_r ceil(log2 P)            (residual and correction norms, energies)
with f = factorizations per Newton iteration and f_t = tangents per iteration (both measured),
R_f the dense rate implied by the 1-rank factorization (2 N (e/2)^2 flop for e factor entries
per DoF) and R_s = 4 e N / T_s. For a mesh that was not run (8 x 8 across, 512 along), e
scales with g (the fill per DoF of a slender bar is a few separators), the 1-rank times with
the flop and entry counts.

usage: /usr/bin/python3 benchmarks/mpi_projection.py RUNS [--alpha 1.5e-6] [--overhead 0.5e-6]
       [--bandwidth 1e10] [--allreduce 1.5e-6] [--coupling-seconds T]
(defaults: a cluster interconnect, InfiniBand-like: 1.5 us latency, 0.5 us per further message,
10 GB/s, 1.5 us per allreduce stage; --coupling-seconds: t_c per increment on 4 x 4, from the
free4 case of mpi_scaling.py if RUNS has it. That difference of two measured times came out at
2-4 % of either, within the runs' spread, while a profile (perf) of the explicit 4 x 4 run puts
the joints and the drive at 0.15 % of it, about 20 us per increment: doc/parallel.md's tables
use --coupling-seconds 2e-5. RUNS: mpi_scaling.py's runs.json, or its output root.)"""
import glob
import json
import math
import os
import re
import sys

args = sys.argv[1:]
if os.path.isdir(args[0]):
    # mpi_scaling.py's output root: its runs' measured.json (CASE_RrTt_REP directories)
    runs = []
    for path in glob.glob(os.path.join(args[0], '*', 'measured.json')):
        match = re.fullmatch(r'(\w+?)_(\d+)r(\d+)t_\d+', os.path.basename(os.path.dirname(path)))
        if match:
            info, load = json.load(open(path))
            runs.append(dict(case=match[1], ranks=int(match[2]), threads=int(match[3]), load=load, **info))
else:
    runs = json.load(open(args[0]))


def option(name, default):
    return float(args[args.index(name) + 1]) if name in args else default


alpha = option('--alpha', 1.5e-6)
overhead = option('--overhead', 0.5e-6)
bandwidth = option('--bandwidth', 1e10)
allreduce = option('--allreduce', 1.5e-6)
RANKS = [1, 2, 4, 8, 16, 32, 64, 128, 256]


def fastest(case, ranks=1, threads=1):
    candidates = [r for r in runs if r['case'] == case and r['ranks'] == ranks and r['threads'] == threads]
    return min(candidates, key=lambda r: r['wall_seconds']) if candidates else None


def stepping(r):
    return r['ns_per_dof_per_step'] * 1e-9 * r['dofs']


def plane(n):
    return 3 * (2 * n + 1) ** 2


def dofs(n, along):
    return 9 * (2 * along + 1) * (2 * n + 1) ** 2


def levels(p):
    return math.ceil(math.log2(p)) if p > 1 else 0


# The couplings' cost per increment: explicit 4 x 4 with and without joints and drive. It is a
# difference of two measured times, a few percent of either, so machine noise can make it
# negative: it is then taken as 0 (and said so).
with_c, free = fastest('explicit4'), fastest('free4')
t_c4_measured = stepping(with_c) - stepping(free) if free else 0.0
t_c4 = option('--coupling-seconds', max(t_c4_measured, 0.0))


def explicit_time(p, n_dofs, g, t_dof, t_c, broadcast=True):
    parts = {
        'compute': t_dof * n_dofs / p,
        'couplings': t_c,
        'exchanges': 6 * (alpha + 2 * 8 * g / bandwidth) if p > 1 else 0.0,
        'broadcast': (alpha + (p - 1) * (overhead + 8 * g / bandwidth)) if p > 1 and broadcast else 0.0,
        'reductions': 2 * allreduce * levels(p),
    }
    return sum(parts.values()), parts


def report_explicit(title, n, along, t_dof, t_c):
    n_dofs, g = dofs(n, along), plane(n)
    print(f'\n{title}: {n} x {n} across, {along} along, {n_dofs:,} DoFs, node plane g = {g} DoFs, '
          f'slices up to P = {3 * along}; t_dof = {1e9 * t_dof:.0f} ns, couplings t_c = {1e6 * t_c:.0f} us')
    print('| ranks | DoFs per rank | compute us | couplings us | exchanges + reductions us | '
          'broadcast us | per increment us | speed-up | efficiency | without the broadcast: '
          'speed-up / efficiency |')
    print('|---|---|---|---|---|---|---|---|---|---|')
    t1, _ = explicit_time(1, n_dofs, g, t_dof, t_c)
    for p in RANKS:
        t, parts = explicit_time(p, n_dofs, g, t_dof, t_c)
        t_fix, _ = explicit_time(p, n_dofs, g, t_dof, t_c, broadcast=False)
        mark = '' if p <= 3 * along else ' (beyond slices)'
        print(f'| {p}{mark} | {n_dofs / p:,.0f} | {1e6 * parts["compute"]:.0f} | '
              f'{1e6 * parts["couplings"]:.0f} | {1e6 * (parts["exchanges"] + parts["reductions"]):.0f} | '
              f'{1e6 * parts["broadcast"]:.0f} | {1e6 * t:.0f} | {t1 / t:.1f} | {t1 / t / p:.2f} | '
              f'{t1 / t_fix:.1f} / {t1 / t_fix / p:.2f} |')


e4, e8 = fastest('explicit4'), fastest('explicit8')
t_dof4 = e4['ns_per_dof_per_step'] * 1e-9
t_dof8 = e8['ns_per_dof_per_step'] * 1e-9
# The couplings' work grows with the joint faces' DoFs (6 faces of one node plane each).
t_c8 = t_c4 * plane(8) / plane(4)
print(f'Explicit, measured on 1 rank, 1 thread: {1e9 * t_dof4:.0f} ns (4 x 4) and {1e9 * t_dof8:.0f} ns '
      f'(8 x 8) per DoF per increment; couplings {1e6 * t_c4:.0f} us per increment on 4 x 4 '
      f'(with and without joints and drive), taken as {1e6 * t_c8:.0f} us on 8 x 8')
print(f'couplings measured: {1e6 * t_c4_measured:.0f} us per increment (explicit4 {1e6 * stepping(with_c):.0f} us, '
      f'free4 {1e6 * stepping(free):.0f} us per increment)' if free else 'couplings: no free4 run, taken as 0')


def check_two_ranks(case, n, along, t_dof, t_c):
    """The model at P = 2 against the measured 2-rank run (stepping per increment)."""
    two = fastest(case, 2)
    if two:
        model, _ = explicit_time(2, dofs(n, along), plane(n), t_dof, t_c)
        print(f'{case} on 2 ranks: measured {1e6 * stepping(two):.0f} us per increment, model '
              f'{1e6 * model:.0f} us (communication measured: '
              f'{1e6 * max(two["rank_communication_seconds"]) / two["increments"]:.0f} us per increment '
              f'on the slower rank, waiting included)')


print(f'network: latency {1e6 * alpha:.1f} us, {1e6 * overhead:.1f} us per further message, '
      f'{bandwidth / 1e9:.0f} GB/s, allreduce {1e6 * allreduce:.1f} us per stage')
check_two_ranks('explicit4', 4, 32, t_dof4, t_c4)
check_two_ranks('explicit8', 8, 32, t_dof8, t_c8)
report_explicit('Explicit, the refined three-bar', 4, 32, t_dof4, t_c4)
report_explicit('Explicit, 8 x 8 three-bar', 8, 32, t_dof8, t_c8)
report_explicit('Explicit, fine mesh', 8, 512, t_dof4, t_c8)


def implicit_time(p, n_dofs, g, m):
    """Per Newton iteration; m: the 1-rank quantities."""
    exchanges = 4 * (alpha + 2 * 8 * g / bandwidth) if p > 1 else 0.0
    broadcast = (alpha + (p - 1) * (overhead + 8 * g / bandwidth)) if p > 1 else 0.0
    matrix = m['tangents'] * (alpha + 2 * g * 190 * 12 / bandwidth) if p > 1 else 0.0
    top = 12.7 * g ** 3 / (m['R_f'] * min(p, 4))
    parts = {
        'assembly': m['assembly'] * n_dofs / p + exchanges + broadcast + matrix,
        'factorization': m['factorizations'] * (m['T_f'] / p + levels(p) * top),
        'solve': (m['T_s'] / p + 2 * levels(p) * (alpha + 8 * g / bandwidth + 12 * g ** 2 / m['R_s'])
                  + ((2 * (p - 1) * overhead + 2 * 8 * n_dofs / bandwidth) if p > 1 else 0.0)),
        'reductions': 4 * allreduce * levels(p),
    }
    return sum(parts.values()), parts


def report_implicit(title, n, along, m):
    n_dofs, g = dofs(n, along), plane(n)
    print(f'\n{title}: {n} x {n} across, {along} along, {n_dofs:,} DoFs, g = {g}; 1 rank: '
          f'factorization {m["T_f"]:.3g} s ({m["entries"] / 1e6:.0f} M entries, '
          f'{m["entries"] * 12 / 2 ** 30:.1f} GiB), solve {1e3 * m["T_s"]:.3g} ms, assembly '
          f'{1e9 * m["assembly"]:.0f} ns per DoF per iteration, {m["factorizations"]:.3f} '
          f'factorizations per iteration')
    pessimistic = 'solver_two_ranks' in m
    print('| ranks | DoFs per rank | assembly ms | factorization ms | solve ms | per Newton iteration ms | '
          'speed-up | efficiency | factors per rank GiB |'
          + (' speed-up with the solver as measured on 2 ranks |' if pessimistic else ''))
    print('|---|---|---|---|---|---|---|---|---|' + ('---|' if pessimistic else ''))
    t1, _ = implicit_time(1, n_dofs, g, m)
    for p in RANKS:
        t, parts = implicit_time(p, n_dofs, g, m)
        mark = '' if p <= 3 * along else ' (beyond slices)'
        extra = ''
        if pessimistic:
            slow = t if p == 1 else parts['assembly'] + parts['reductions'] + m['solver_two_ranks']
            extra = f' {t1 / slow:.1f} |'
        print(f'| {p}{mark} | {n_dofs / p:,.0f} | {1e3 * parts["assembly"]:.2f} | '
              f'{1e3 * parts["factorization"]:.2f} | {1e3 * parts["solve"]:.2f} | {1e3 * t:.2f} | '
              f'{t1 / t:.1f} | {t1 / t / p:.2f} | {m["entries"] * 12 / 2 ** 30 / p:.2f} |' + extra)


imp = fastest('implicit')
iterations = imp['newton_iterations']
n4 = imp['dofs']
entries4 = imp['factor_nonzeros']
T_f4 = imp['factorization_seconds'] / imp['factorizations']
T_s4 = imp['linear_solve_seconds'] / iterations
e_per_dof4 = entries4 / n4
R_f = 2 * n4 * (e_per_dof4 / 2) ** 2 / T_f4
R_s = 4 * entries4 / T_s4
m4 = dict(assembly=imp['assembly_seconds'] / iterations / n4, T_f=T_f4, T_s=T_s4, R_f=R_f, R_s=R_s,
          factorizations=imp['factorizations'] / iterations, tangents=imp['factorizations'] / iterations,
          entries=entries4)
print(f'\nImplicit, measured on 1 rank, 1 thread (4 x 4, {iterations} Newton iterations, '
      f'{imp["factorizations"]} factorizations): {e_per_dof4:.0f} factor entries per DoF, implied dense rate '
      f'R_f = {R_f / 1e9:.1f} Gflop/s, solve rate R_s = {R_s / 1e9:.1f} Gflop/s')
two = fastest('implicit', 2)
if two:
    model, parts = implicit_time(2, n4, plane(4), m4)
    measured = {'assembly': two['assembly_seconds'] / iterations,
                'factorization': two['factorization_seconds'] / iterations,
                'solve': two['linear_solve_seconds'] / iterations}
    print('implicit on 2 ranks, per Newton iteration: ' + ', '.join(
        f'{k} measured {1e3 * v:.1f} ms, model {1e3 * parts[k]:.1f} ms' for k, v in measured.items()))
    # What the model cannot promise: MUMPS was slower on 2 ranks of this machine than on 1. The
    # pessimistic variant keeps the solver at its measured 2-rank time for every P > 1.
    m4['solver_two_ranks'] = measured['factorization'] + measured['solve']
report_implicit('Implicit, the refined three-bar', 4, 32, m4)
n_fine = dofs(8, 512)
e_fine = e_per_dof4 * plane(8) / plane(4)
m_fine = dict({k: v for k, v in m4.items() if k != 'solver_two_ranks'}, T_f=2 * n_fine * (e_fine / 2) ** 2 / R_f, T_s=4 * e_fine * n_fine / R_s,
              entries=e_fine * n_fine)
report_implicit('Implicit, fine mesh (projected 1-rank times)', 8, 512, m_fine)
