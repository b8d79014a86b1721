"""Static large deflection of a slender cantilever (L/a = 100) under a fixed-direction tip
load, against the elastica: tip displacements for P L^2 / EI = 1 and 2 within 1 %. The
reference is computed here by shooting on EI theta'' = -P cos(theta) (theta(0) = 0,
theta'(L) = 0) with RK4, and printed beside Mattiasson's (1981) tabulated values."""
import math
import numpy as np
from _harness import run, prm, check_close, finish

E, a, L = 70000.0, 10.0, 1000.0
EI = E * a**4 / 12


def elastica(k, n=4000):
    """Tip (u/L shortening, v/L deflection) of the elastica theta'' = -k cos(theta), s in [0,1]."""
    def shoot(kappa0):
        h = 1.0 / n
        y = np.array([0.0, kappa0, 0.0, 0.0])  # theta, theta', x, y

        def f(y):
            return np.array([y[1], -k * math.cos(y[0]), math.cos(y[0]), math.sin(y[0])])
        for _ in range(n):
            k1 = f(y); k2 = f(y + h / 2 * k1); k3 = f(y + h / 2 * k2); k4 = f(y + h * k3)
            y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        return y
    lo, hi = 0.0, k  # theta'(0) = k x_tip lies in (0, k]
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if shoot(mid)[1] > 0:
            hi = mid
        else:
            lo = mid
    y = shoot(0.5 * (lo + hi))
    return 1 - y[2], y[3]


mattiasson = {1: (0.05643, 0.30172), 2: (0.16064, 0.49346)}
for k in [1, 2]:
    u_ref, v_ref = elastica(k)
    print(f'P L^2/EI = {k}: elastica u/L = {u_ref:.5f}, v/L = {v_ref:.5f} '
          f'(Mattiasson {mattiasson[k][0]}, {mattiasson[k][1]})')
    P = k * EI / L**2
    h = run(prm('elastica_static.prm'), f'elastica_{k}', [f'Load TIP/Vector=0, {-P / a**2!r}, 0'])
    check_close(f'k = {k}: tip deflection v/L', -h['TIP_uy'][-1] / L, v_ref, 0.01)
    check_close(f'k = {k}: tip shortening u/L', -h['TIP_ux'][-1] / L, u_ref, 0.01)
finish()
