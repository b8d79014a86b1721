"""The spin-up manoeuvre of prm/spin_up.prm (Kane, Ryan & Banerjee 1987): the prescribed hub
angle and the numbers read off a run's history.csv, shared by benchmarks/spin_up.py and
tests/regression/spin_up_fe.py."""
import numpy as np

# The beam of prm/spin_up.prm (mm, t, s).
LENGTH = 10000.0
YOUNGS_MODULUS = 4666.667
DENSITY = 2.0e-10
SPIN_UP_TIME = 15.0


def hub_angle(t, ws, Ts=SPIN_UP_TIME):
    """theta(t) of the Amplitude SPIN (rad)."""
    t = np.asarray(t, dtype=float)
    ramp = ws / Ts * (t**2 / 2 + (Ts / (2 * np.pi))**2 * (np.cos(2 * np.pi * t / Ts) - 1))
    return np.where(t < Ts, ramp, ws * (t - Ts / 2))


def centrifugal_stretch(ws):
    """Tip stretch of a rod hinged at one end turning at ws: N(x) = rho A ws^2 (L^2 - x^2)/2,
    u(L) = int_0^L N/(EA) dx = rho ws^2 L^3 / (3 E) (length)."""
    return DENSITY * ws**2 * LENGTH**3 / (3 * YOUNGS_MODULUS)


def metrics(h, ws, Ts=SPIN_UP_TIME):
    """Peak transverse tip deflection in the rotating frame (min, max, their times), the
    residual vibration after Ts (half the peak-to-peak of TIP_frame_uy over [Ts, end]), its
    mean, the axial tip displacement at the end, the energy balance error relative to max W_ext
    and the hub's angle error against theta(t)."""
    t, uy = h['time'], h['TIP_frame_uy']
    after = t >= Ts - 1e-9
    i_min, i_max = int(np.argmin(uy)), int(np.argmax(uy))
    dissipated = h['E_visc'] + h['E_damp']
    balance = h['W_ext'] - (h['E_kin'] + h['E_int'] + h['E_joint'] + dissipated)
    return {
        'uy_min': uy[i_min], 't_min': t[i_min], 'uy_max': uy[i_max], 't_max': t[i_max],
        'residual': 0.5 * (uy[after].max() - uy[after].min()),
        'mean_after': uy[after].mean(),
        'ux_end': h['TIP_frame_ux'][-1],
        'ux_mean_after': h['TIP_frame_ux'][after].mean(),
        'balance': np.abs(balance).max() / np.abs(h['W_ext']).max(),
        'angle_error': np.abs(h['HUB_angle'] - hub_angle(t, ws, Ts)).max(),
    }
