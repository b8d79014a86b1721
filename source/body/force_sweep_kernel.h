// The vectorized force sweep (theory Eqs. 8, 15, 26), written once and compiled once per
// instruction set: source/body/force_sweep_<isa>.cc include this file inside a namespace of
// their own, after flexmbd/body/force_sweep_data.h, and are compiled with that instruction
// set's flags. It uses no template or inline function defined elsewhere, so no code compiled
// here can be linked into a path that must run on any processor. No include guard and no
// includes of its own, on purpose; log1p is __builtin_log1p, a call into libm.
//
// One batch holds W cells, one per SIMD lane; every quantity is a lane vector (GCC's vector
// extension: arithmetic on all lanes, lowered to whatever registers the flags give). Per
// batch:
//   gather u, v (3 x n^3 nodes)  ->  values at the Gauss points (three 1D passes of the shape
//   matrix)  ->  reference gradients (one 1D pass of the collocation derivative per
//   direction)  ->  at each point: Grad u = G J^-1, the stresses, r = JxW P J^-T  ->  the
//   transposed passes  ->  scatter-add into the force vectors.
// Collocation at the Gauss points makes the gradient 3 + 3 small passes instead of 9.

template <int W>
struct LaneType
{
  typedef double type __attribute__((vector_size(8 * W)));
};

template <int W, int N>
class ForceSweep
{
public:
  using V                 = typename LaneType<W>::type;
  static constexpr int N3 = N * N * N;

  static void
  run(const ForceSweepData &d,
      const unsigned int    first,
      const unsigned int    last,
      ForceSweepOutput     &out)
  {
    Shape shape;
    for (int k = 0; k < N * N; ++k)
      {
        shape.values[k]    = broadcast(d.shape_values[k]);
        shape.gradients[k] = broadcast(d.collocation_gradients[k]);
      }
    for (unsigned int b = first; b < last; ++b)
      batch(d, shape, b, out);
  }

private:
  /** The 1D matrices, each entry on every lane. */
  struct Shape
  {
    V values[N * N], gradients[N * N];
  };

  /** One batch's fields: nodal values, then the gradients at the points, overwritten by
   *  the point quantities the transposed passes integrate. */
  struct Work
  {
    V u[3][N3], v[3][N3];
    V grad_u[3][3][N3], grad_v[3][3][N3], bulk[3][3][N3];
  };

  /** Per lane: lambda, mu, density, wave speed, L_e. */
  struct Lanes
  {
    V lambda, mu, density, wave_speed, length;
  };

  /** The viscous rates of the sweep. */
  struct Rates
  {
    double beta_R, b1, b2;
    bool   damping, bulk;
  };

  /** What a point's stress update returns (stresses are written in place). */
  struct PointStresses
  {
    V P[3][3], P_d[3][3], P_b[3][3];
    V energy_density;
  };

  static V
  broadcast(const double x)
  {
    V v = {};
    return v + x;
  }

  static V
  load(const double *p)
  {
    V v;
    __builtin_memcpy(&v, p, sizeof(V));
    return v;
  }

  /** One 1D pass along direction D over the n^3 tensor: out = M in (or M^T in), or +=. */
  template <int D, bool transpose, bool add>
  static inline void
  pass(const V *M, const V *in, V *out)
  {
    constexpr int stride = D == 0 ? 1 : (D == 1 ? N : N * N);
#pragma GCC unroll 4
    for (int k = 0; k < N; ++k)
#pragma GCC unroll 4
      for (int j = 0; j < N; ++j)
        {
          const int base = D == 0 ? N * (j + N * k) : (D == 1 ? j + N * N * k : j + N * k);
          V         x[N];
#pragma GCC unroll 4
          for (int i = 0; i < N; ++i)
            x[i] = in[base + i * stride];
#pragma GCC unroll 4
          for (int q = 0; q < N; ++q)
            {
              V s = x[0] * (transpose ? M[q] : M[q * N]);
#pragma GCC unroll 4
              for (int i = 1; i < N; ++i)
                s += x[i] * (transpose ? M[i * N + q] : M[q * N + i]);
              if (add)
                out[base + q * stride] += s;
              else
                out[base + q * stride] = s;
            }
        }
  }

  /** Reference gradients [direction][point] of one component's nodal values. */
  static void
  gradients(const Shape &shape, const V *nodal, V (*gradient)[N3])
  {
    V at_points[N3];
    pass<0, false, false>(shape.values, nodal, at_points);
    pass<1, false, false>(shape.values, at_points, at_points);
    pass<2, false, false>(shape.values, at_points, at_points);
    pass<0, false, false>(shape.gradients, at_points, gradient[0]);
    pass<1, false, false>(shape.gradients, at_points, gradient[1]);
    pass<2, false, false>(shape.gradients, at_points, gradient[2]);
  }

  /** The transpose of gradients(): nodal forces of one component. */
  static void
  integrate(const Shape &shape, const V (*r)[N3], V *nodal)
  {
    V at_points[N3];
    pass<0, true, false>(shape.gradients, r[0], at_points);
    pass<1, true, true>(shape.gradients, r[1], at_points);
    pass<2, true, true>(shape.gradients, r[2], at_points);
    pass<2, true, false>(shape.values, at_points, at_points);
    pass<1, true, false>(shape.values, at_points, at_points);
    pass<0, true, false>(shape.values, at_points, nodal);
  }

  static void
  gather(const unsigned int *index, const double *from, V *to)
  {
    for (int k = 0; k < 3 * N3; ++k)
      {
        V x;
        for (int l = 0; l < W; ++l)
          x[l] = from[index[k * W + l]];
        to[k] = x;
      }
  }

  static void
  scatter_add(const unsigned int *index, const V *from, double *to)
  {
    for (int k = 0; k < 3 * N3; ++k)
      for (int l = 0; l < W; ++l)
        to[index[k * W + l]] += from[k][l];
  }

  /** Whether any lane of @p J is not positive (an inverted element). */
  static bool
  any_not_positive(const V &J)
  {
    bool bad = false;
    for (int l = 0; l < W; ++l)
      bad = bad || !(J[l] > 0.0);
    return bad;
  }

  /** cof F = det(F) F^-T. */
  __attribute__((always_inline)) static inline void
  cofactor(const V (&F)[3][3], V (&c)[3][3])
  {
    c[0][0] = F[1][1] * F[2][2] - F[1][2] * F[2][1];
    c[0][1] = F[1][2] * F[2][0] - F[1][0] * F[2][2];
    c[0][2] = F[1][0] * F[2][1] - F[1][1] * F[2][0];
    c[1][0] = F[0][2] * F[2][1] - F[0][1] * F[2][2];
    c[1][1] = F[0][0] * F[2][2] - F[0][2] * F[2][0];
    c[1][2] = F[0][1] * F[2][0] - F[0][0] * F[2][1];
    c[2][0] = F[0][1] * F[1][2] - F[0][2] * F[1][1];
    c[2][1] = F[0][2] * F[1][0] - F[0][0] * F[1][2];
    c[2][2] = F[0][0] * F[1][1] - F[0][1] * F[1][0];
  }

  /** C = A B. */
  __attribute__((always_inline)) static inline void
  multiply(const V (&A)[3][3], const V (&B)[3][3], V (&C)[3][3])
  {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        C[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
  }

  /** The symmetric part of F^T Grad v: the rate of Green-Lagrange strain (theory Eq. 15). */
  __attribute__((always_inline)) static inline void
  strain_rate(const V (&F)[3][3], const V (&H_dot)[3][3], V (&E_dot)[3][3])
  {
    V G[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        G[i][j] = F[0][i] * H_dot[0][j] + F[1][i] * H_dot[1][j] + F[2][i] * H_dot[2][j];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        E_dot[i][j] = 0.5 * (G[i][j] + G[j][i]);
  }

  /** St. Venant-Kirchhoff: S = lambda tr(E) I + 2 mu E with E = (H + H^T + H^T H)/2 (free of
   *  cancellation at small strain), P = F S; damping P_d = F beta_R C:E_dot. */
  __attribute__((always_inline)) static inline void
  st_venant_kirchhoff(const V (&H)[3][3],
                      const V (&F)[3][3],
                      const V (&H_dot)[3][3],
                      const Lanes   &m,
                      const Rates   &rates,
                      PointStresses &s)
  {
    V E[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        {
          const V hh = H[0][i] * H[0][j] + H[1][i] * H[1][j] + H[2][i] * H[2][j];
          E[i][j]    = 0.5 * (H[i][j] + H[j][i] + hh);
        }
    const V tr = E[0][0] + E[1][1] + E[2][2];
    V       S[3][3];
    V       EE = {};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        {
          S[i][j] = (2.0 * m.mu) * E[i][j];
          EE += E[i][j] * E[i][j];
        }
    for (int d = 0; d < 3; ++d)
      S[d][d] += m.lambda * tr;
    s.energy_density = 0.5 * m.lambda * tr * tr + m.mu * EE;
    multiply(F, S, s.P);
    if (rates.damping)
      {
        V E_dot[3][3];
        strain_rate(F, H_dot, E_dot);
        const V tr_dot = E_dot[0][0] + E_dot[1][1] + E_dot[2][2];
        V       S_v[3][3];
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            S_v[i][j] = (2.0 * rates.beta_R) * m.mu * E_dot[i][j];
        for (int d = 0; d < 3; ++d)
          S_v[d][d] += rates.beta_R * m.lambda * tr_dot;
        multiply(F, S_v, s.P_d);
      }
  }

  /** Neo-Hooke (as NeoHooke::evaluate): S = mu C^-1 2E (symmetrized) + lambda ln J C^-1, J - 1
   *  without cancellation; damping through its tangent, C:E_dot = lambda (C^-1:E_dot) C^-1 +
   *  2 (mu - lambda ln J) C^-1 E_dot C^-1. Returns whether a lane inverted. */
  static bool
  neo_hooke(const V (&H)[3][3],
            const V (&F)[3][3],
            const V (&H_dot)[3][3],
            const Lanes   &m,
            const Rates   &rates,
            PointStresses &s)
  {
    const V tr_H  = H[0][0] + H[1][1] + H[2][2];
    V       tr_HH = {};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        tr_HH += H[i][j] * H[j][i];
    const V det_H = H[0][0] * (H[1][1] * H[2][2] - H[1][2] * H[2][1]) -
                    H[0][1] * (H[1][0] * H[2][2] - H[1][2] * H[2][0]) +
                    H[0][2] * (H[1][0] * H[2][1] - H[1][1] * H[2][0]);
    V          J_m1     = tr_H + 0.5 * (tr_H * tr_H - tr_HH) + det_H;
    const bool inverted = any_not_positive(1.0 + J_m1);
    V          log_J;
    for (int l = 0; l < W; ++l)
      log_J[l] = J_m1[l] > -1.0 ? __builtin_log1p(J_m1[l]) : 0.0;
    V two_E[3][3], C[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        {
          two_E[i][j] =
              H[i][j] + H[j][i] + H[0][i] * H[0][j] + H[1][i] * H[1][j] + H[2][i] * H[2][j];
          C[i][j] = two_E[i][j];
        }
    for (int d = 0; d < 3; ++d)
      C[d][d] += 1.0;
    V C_inv[3][3];
    cofactor(C, C_inv); // C is symmetric: its cofactor is its adjugate
    const V inv_det = 1.0 / (C[0][0] * C_inv[0][0] + C[0][1] * C_inv[0][1] + C[0][2] * C_inv[0][2]);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        C_inv[i][j] *= inv_det;
    V M[3][3], S[3][3];
    multiply(C_inv, two_E, M);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        S[i][j] = m.mu * (0.5 * (M[i][j] + M[j][i])) + m.lambda * log_J * C_inv[i][j];
    s.energy_density = 0.5 * m.mu * (two_E[0][0] + two_E[1][1] + two_E[2][2]) - m.mu * log_J +
                       0.5 * m.lambda * log_J * log_J;
    multiply(F, S, s.P);
    if (rates.damping)
      {
        V E_dot[3][3];
        strain_rate(F, H_dot, E_dot);
        V contraction = {};
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            contraction += C_inv[i][j] * E_dot[i][j];
        V A[3][3], B[3][3], S_v[3][3];
        multiply(C_inv, E_dot, A);
        multiply(A, C_inv, B);
        const V shear = 2.0 * (m.mu - m.lambda * log_J);
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            S_v[i][j] = rates.beta_R * (m.lambda * contraction * C_inv[i][j] + shear * B[i][j]);
        multiply(F, S_v, s.P_d);
      }
    return inverted;
  }

  /** Abaqus/Explicit's bulk viscosity (theory Eq. 26): q = rho L_e rate (b1 c_d - b2^2 L_e
   *  min(0, rate)), rate = tr(F_dot F^-1) = cof F : Grad v / J, P_b = q cof F. Returns
   *  whether a lane inverted. */
  __attribute__((always_inline)) static inline bool
  bulk_viscosity(const V (&F)[3][3],
                 const V (&H_dot)[3][3],
                 const Lanes   &m,
                 const Rates   &rates,
                 PointStresses &s)
  {
    V cof[3][3];
    cofactor(F, cof);
    const V    J        = F[0][0] * cof[0][0] + F[0][1] * cof[0][1] + F[0][2] * cof[0][2];
    const bool inverted = any_not_positive(J);
    V          rate     = {};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        rate += cof[i][j] * H_dot[i][j];
    rate /= J;
    const V zero        = {};
    const V compression = rate < zero ? rate : zero;
    const V q           = m.density * m.length * rate *
                (rates.b1 * m.wave_speed - (rates.b2 * rates.b2) * m.length * compression);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        s.P_b[i][j] = q * cof[i][j];
    return inverted;
  }

  static void
  batch(const ForceSweepData &d, const Shape &shape, const unsigned int b, ForceSweepOutput &out)
  {
    Work                w;
    const unsigned int *index  = d.dof_indices + static_cast<unsigned long>(b) * 3 * N3 * W;
    const Rates         rates  = {d.beta_R, d.b1, d.b2, d.with_damping, d.with_bulk};
    const bool          need_v = rates.damping || rates.bulk;
    gather(index, out.u, &w.u[0][0]);
    for (int c = 0; c < 3; ++c)
      gradients(shape, w.u[c], w.grad_u[c]);
    if (need_v)
      {
        gather(index, out.v, &w.v[0][0]);
        for (int c = 0; c < 3; ++c)
          gradients(shape, w.v[c], w.grad_v[c]);
      }
    const double *material = d.materials + static_cast<unsigned long>(b) * 5 * W;
    const Lanes   m        = {load(material),
                              load(material + W),
                              load(material + 2 * W),
                              load(material + 3 * W),
                              load(material + 4 * W)};
    const bool    neo      = d.neo_hookean[b] != 0;
    const double *geometry = d.geometry + static_cast<unsigned long>(b) * N3 * 10 * W;
    V             energy   = {};
    bool          inverted = false;
    for (int q = 0; q < N3; ++q)
      {
        V J_inv[3][3];
        for (int k = 0; k < 9; ++k)
          J_inv[k / 3][k % 3] = load(geometry + (q * 10 + k) * W);
        const V JxW = load(geometry + (q * 10 + 9) * W);
        // Grad u = (dU/dXi) (dXi/dX), and the same for v.
        V H[3][3], H_dot[3][3] = {}, F[3][3];
        for (int c = 0; c < 3; ++c)
          for (int j = 0; j < 3; ++j)
            {
              H[c][j] = w.grad_u[c][0][q] * J_inv[0][j] + w.grad_u[c][1][q] * J_inv[1][j] +
                        w.grad_u[c][2][q] * J_inv[2][j];
              if (need_v)
                H_dot[c][j] = w.grad_v[c][0][q] * J_inv[0][j] + w.grad_v[c][1][q] * J_inv[1][j] +
                              w.grad_v[c][2][q] * J_inv[2][j];
              F[c][j] = H[c][j] + (c == j ? 1.0 : 0.0);
            }
        PointStresses s;
        if (neo)
          inverted = neo_hooke(H, F, H_dot, m, rates, s) || inverted;
        else
          st_venant_kirchhoff(H, F, H_dot, m, rates, s);
        if (rates.bulk)
          inverted = bulk_viscosity(F, H_dot, m, rates, s) || inverted;
        energy += s.energy_density * JxW;
        // r = JxW P J^-T: what the transposed passes turn into nodal forces.
        for (int c = 0; c < 3; ++c)
          for (int r = 0; r < 3; ++r)
            {
              w.grad_u[c][r][q] = JxW * (s.P[c][0] * J_inv[r][0] + s.P[c][1] * J_inv[r][1] +
                                         s.P[c][2] * J_inv[r][2]);
              if (rates.damping)
                w.grad_v[c][r][q] = JxW * (s.P_d[c][0] * J_inv[r][0] + s.P_d[c][1] * J_inv[r][1] +
                                           s.P_d[c][2] * J_inv[r][2]);
              if (rates.bulk)
                w.bulk[c][r][q] = JxW * (s.P_b[c][0] * J_inv[r][0] + s.P_b[c][1] * J_inv[r][1] +
                                         s.P_b[c][2] * J_inv[r][2]);
            }
      }
    for (int c = 0; c < 3; ++c)
      integrate(shape, w.grad_u[c], w.u[c]);
    scatter_add(index, &w.u[0][0], out.elastic);
    if (rates.damping)
      {
        for (int c = 0; c < 3; ++c)
          integrate(shape, w.grad_v[c], w.u[c]);
        scatter_add(index, &w.u[0][0], out.damping);
      }
    if (rates.bulk)
      {
        for (int c = 0; c < 3; ++c)
          integrate(shape, w.bulk[c], w.u[c]);
        scatter_add(index, &w.u[0][0], out.bulk);
      }
    double total = 0.0;
    for (int l = 0; l < W; ++l)
      total += energy[l];
    out.batch_energy[b] = total;
    out.inverted        = out.inverted || inverted;
  }
};

/** The sweep with W lanes for the element's nodes per direction (Q1: 2, Q2: 3). */
template <int W>
void
sweep_with_lanes(const ForceSweepData &d,
                 const unsigned int    first,
                 const unsigned int    last,
                 ForceSweepOutput     &out)
{
  if (d.n_1d == 2)
    ForceSweep<W, 2>::run(d, first, last, out);
  else
    ForceSweep<W, 3>::run(d, first, last, out);
}
