#pragma once

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <flexmbd/rom/interface_coordinates.h>

#include <string>
#include <vector>

namespace flexmbd
{
  using dealii::Vector;

  /**
   * Craig–Bampton reduction of one flexible body (doc/theory.md, Sec. 9), built from its FE
   * stiffness K (at the reference state) and consistent mass M:
   *  - b = 6 x (number of interfaces) static constraint modes psi_j: the displacement of least
   *    strain energy with interface coordinate j at 1 and the others at 0,
   *    [K C^T; C 0] [psi_j; mu] = [0; e_j];
   *  - N fixed-interface normal modes: K phi = omega^2 M phi with C phi = 0;
   *  - the reduced matrices M^ = T^T M T, K^ = T^T K T over T = [Psi Phi];
   *  - their orthonormalization K^ q = lambda M^ q (as Adams does when it reads an MNF):
   *    6 rigid-body modes (lambda ~ 0) and b + N - 6 flexible ones, with their frequencies.
   * DoFs marked excluded (other bodies of the mesh, prescribed ones) are not part of the body.
   */
  class CraigBampton
  {
  public:
    struct Parameters
    {
      unsigned int n_normal_modes  = 10;
      double       shift_frequency = 0.0; ///< of the fixed-interface eigensolver (Hz); 0: auto
    };

    CraigBampton(const dealii::SparseMatrix<double>      &stiffness,
                 const dealii::SparseMatrix<double>      &mass,
                 const std::vector<bool>                 &excluded,
                 const std::vector<InterfaceCoordinates> &interfaces,
                 const Parameters                        &parameters);

    unsigned int
    n_boundary() const
    {
      return constraint_modes.size();
    }
    unsigned int
    n_normal() const
    {
      return normal_modes.size();
    }
    /** b + N: the size of the reduced model. */
    unsigned int
    size() const
    {
      return basis.size();
    }
    /** Column k of T = [Psi Phi]: a constraint mode (k < b) or a fixed-interface mode. */
    const Vector<double> &
    basis_vector(unsigned int k) const
    {
      return basis[k];
    }
    /** Frequencies of the fixed-interface modes (Hz). */
    const std::vector<double> &
    fixed_interface_frequencies() const
    {
      return fixed_frequencies;
    }
    const dealii::FullMatrix<double> &
    reduced_mass() const
    {
      return M_hat;
    }
    const dealii::FullMatrix<double> &
    reduced_stiffness() const
    {
      return K_hat;
    }
    /** The orthonormalized modes: eigenvalues lambda_k (1/s^2), ascending ... */
    const std::vector<double> &
    modal_eigenvalues() const
    {
      return lambda;
    }
    /** ... their frequencies (Hz; the six rigid ones ~ 0) ... */
    double
    modal_frequency(unsigned int k) const;
    /** ... and their coordinates in T: column k of Q, q_k^T M^ q_k = 1. */
    const dealii::FullMatrix<double> &
    modal_transformation() const
    {
      return Q;
    }
    /** The displacement field of orthonormal mode k, T Q e_k. */
    Vector<double>
    modal_shape(unsigned int k) const;

  private:
    std::vector<Vector<double>> constraint_modes, normal_modes, basis;
    std::vector<double>         fixed_frequencies;
    dealii::FullMatrix<double>  M_hat, K_hat, Q;
    std::vector<double>         lambda;
  };
} // namespace flexmbd
