"""Read a flexmbd history.csv ('#' provenance lines, one header row) into numpy columns."""
import numpy as np


def read_history(path):
    with open(path) as f:
        lines = [l for l in f if not l.startswith('#')]
    names = lines[0].strip().split(',')
    rows = [[float(x) for x in l.strip().split(',')] for l in lines[1:] if l.strip()]
    data = np.array(rows).reshape(-1, len(names))
    return {n: data[:, i] for i, n in enumerate(names)}
