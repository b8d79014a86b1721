#pragma once

namespace flexmbd
{
  /**
   * What the vectorized force sweep reads: plain arrays, so that the kernels compiled for
   * different instruction sets (source/body/force_sweep_*.cc) share no inline function or
   * template with the rest of the program (the linker could otherwise pick an AVX-512 copy
   * of one for code that runs on any processor).
   *
   * Cells come in batches of W (the kernel's lane count), one cell per lane; every array has the
   * lane index innermost. A batch's unused lanes repeat its first cell with zero weights (JxW = 0),
   * so they add exactly nothing.
   */
  struct ForceSweepData
  {
    unsigned int n_1d;      ///< nodes per direction = Gauss points per direction (degree + 1)
    unsigned int n_batches; ///< in all
    /** [q][i]: the 1D Lagrange basis through the element's nodes at the Gauss points. */
    const double *shape_values;
    /** [q][p]: the derivative at Gauss point q of the 1D Lagrange basis through the Gauss
     *  points (the collocation derivative). */
    const double *collocation_gradients;
    /** [batch][component * n_1d^3 + node][lane]: the sweep vectors' local indices, nodes in
     *  lexicographic order (x fastest). */
    const unsigned int *dof_indices;
    /** [batch][q][10][lane]: the inverse Jacobian dXi_d/dX_j (row d, column j), then JxW. */
    const double *geometry;
    /** [batch][5][lane]: lambda, mu, density, dilatational wave speed, L_e. */
    const double *materials;
    /** [batch]: 1 for neo-Hookean cells, 0 for St. Venant-Kirchhoff (a batch has one model). */
    const unsigned char *neo_hookean;
    double               beta_R;       ///< stiffness-proportional Rayleigh damping (s)
    double               b1, b2;       ///< bulk viscosity
    bool                 with_damping; ///< beta_R != 0
    bool                 with_bulk;    ///< b1 != 0 or b2 != 0
  };

  /** Where one part of a sweep writes (one part per thread, each with its own force arrays). */
  struct ForceSweepOutput
  {
    const double *u, *v;                    ///< displacement and velocity, local indices
    double       *elastic, *damping, *bulk; ///< forces added, local indices
    double       *batch_energy;             ///< strain energy per batch, overwritten
    bool          inverted;                 ///< set when an element inverts (det F <= 0)
  };

  /** A sweep over batches [first, last). */
  using ForceSweepFunction = void (*)(const ForceSweepData &data,
                                      unsigned int          first,
                                      unsigned int          last,
                                      ForceSweepOutput     &out);
} // namespace flexmbd
