"""Benchmark (not a test): this machine's limits for the flop and bandwidth account of the hot
loops (doc/benchmarks.md). Compiles benchmarks/machine_limits.cc with the widest SIMD flags the
processor takes (as the explicit force kernel's Automatic path does) and prints its figures:
FMA Gflop/s on one core and on all, triad GB/s from memory (one core, all) and from cache
(5265-entry arrays, the default three-bar's DoFs).

usage: /usr/bin/python3 benchmarks/machine_limits.py [work_dir]"""
import os
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
work = sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp()
flags = set()
for line in open('/proc/cpuinfo'):
    if line.startswith('flags'):
        flags = set(line.split(':', 1)[1].split())
        break
isa = (['-mavx512f', '-mfma'] if 'avx512f' in flags else
       ['-mavx2', '-mfma'] if {'avx2', 'fma'} <= flags else [])
binary = os.path.join(work, 'machine_limits')
subprocess.run(['g++', '-O2', '-std=c++17', '-pthread', *isa, os.path.join(here, 'machine_limits.cc'),
                '-o', binary], check=True)
model = [l.split(':', 1)[1].strip() for l in open('/proc/cpuinfo') if l.startswith('model name')][0]
print(f'processor: {model}; flags for the kernel: {" ".join(isa) or "(baseline SSE2)"}')
print(subprocess.run([binary], capture_output=True, text=True, check=True).stdout, end='')
