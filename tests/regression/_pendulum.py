"""The driven pendulum of prm/pendulum.prm as a rigid body: a 400 x 10 x 10 mm bar hinged at
its end face, turned by M(t) = M0 S(t / tau) (the smooth step), so that
theta(t) = (M0 / I_A) int_0^t int_0^s S(r / tau) dr ds with I_A = m (L^2/3 + a^2/12)."""
rho, a, L, M0, tau = 7.8e-9, 10.0, 400.0, 2e4, 0.01
m = rho * a * a * L
I_A = m * (L**2 / 3 + a**2 / 12)


def theta_exact(t):
    """The rigid pendulum's rotation at time t (rad)."""
    x = min(t / tau, 1.0)
    th = tau**2 * (0.5 * x**5 - 0.5 * x**6 + x**7 / 7)  # double integral of the smooth step
    if t > tau:
        th = tau**2 / 7 + 0.5 * tau * (t - tau) + 0.5 * (t - tau)**2
    return M0 / I_A * th


def omega_end(t):
    """Its angular velocity once the moment is steady (t > tau, rad/s)."""
    return M0 / I_A * (0.5 * tau + (t - tau))
