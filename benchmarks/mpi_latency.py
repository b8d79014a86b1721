"""Benchmark (not a test): the MPI costs that the scaling projection (benchmarks/mpi_projection.py,
doc/parallel.md) rests on, measured between two ranks of this machine: one-way time of a message
of the sizes the three-bar exchanges (a node plane of the 4 x 4 and 8 x 8 cross-sections, 243
and 867 doubles, and their ghost layers) by ping-pong, and an allreduce of 4 doubles (the
explicit energies). Best and median of 5 trials of 2,000 round trips each. Needs mpi4py
(Debian: python3-mpi4py).

usage: OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \\
       mpiexec -n 2 --bind-to none --mca mpi_yield_when_idle 1 /usr/bin/python3 benchmarks/mpi_latency.py"""
import time

import numpy as np
from mpi4py import MPI

comm = MPI.COMM_WORLD
rank = comm.Get_rank()
other = 1 - rank
TRIALS, ROUND_TRIPS = 5, 2000


def timed(body):
    times = []
    for _ in range(TRIALS):
        comm.Barrier()
        start = time.perf_counter()
        for _ in range(ROUND_TRIPS):
            body()
        times.append((time.perf_counter() - start) / ROUND_TRIPS)
    return min(times), float(np.median(times))


def ping_pong(n):
    buffer = np.zeros(n)

    def body():
        if rank == 0:
            comm.Send(buffer, dest=other)
            comm.Recv(buffer, source=other)
        else:
            comm.Recv(buffer, source=other)
            comm.Send(buffer, dest=other)
    best, median = timed(body)
    return best / 2, median / 2  # one way


def allreduce():
    a, b = np.zeros(4), np.zeros(4)
    return timed(lambda: comm.Allreduce(a, b))


assert comm.Get_size() == 2, 'run on 2 ranks'
for n in (1, 243, 729, 867, 2601, 5202):
    best, median = ping_pong(n)
    if rank == 0:
        print(f'one-way message of {n:5d} doubles ({8 * n / 1024:6.1f} KiB): best {1e6 * best:6.2f} us, '
              f'median {1e6 * median:6.2f} us', flush=True)
best, median = allreduce()
if rank == 0:
    print(f'allreduce of 4 doubles, 2 ranks: best {1e6 * best:.2f} us, median {1e6 * median:.2f} us')
