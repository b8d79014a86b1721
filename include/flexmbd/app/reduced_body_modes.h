#pragma once

#include <deal.II/base/tensor.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <flexmbd/rom/reduced_model.h>

#include <string>
#include <vector>

namespace flexmbd
{
  /**
   * The flexible modes of a reduced body in its floating frame (doc/theory.md Sec. 10): their
   * coordinates Qf in the reduced model's basis T, their eigenvalues lambda_k = omega_k^2 and
   * damping ratios, the frame origin X0, the mode fields Phi_k = T Qf_k on the mesh and the
   * geometric stiffness projected onto them. Mean axes: the frame at the centre of mass, the
   * orthonormal modes after the six rigid ones with the file's damping. Attached frame: the
   * frame at the frame interface's reference point, the modes of the body clamped there
   * (AttachedFrameModes), damped by the given ratio at their own frequencies (the file's
   * ratios are for the free modes).
   */
  class ReducedBodyModes
  {
  public:
    /**
     * @p frame_interface empty: mean axes at @p center_of_mass; else the interface of @p rom
     * the frame is attached to, with modal damping ratio @p modal_damping (< 0: by frequency,
     * modal_damping_ratios). @p context ("FILE: Body NAME") starts the messages. Keeps a
     * reference to @p rom.
     */
    ReducedBodyModes(const ReducedModel         &rom,
                     const dealii::Tensor<1, 3> &center_of_mass,
                     const std::string          &frame_interface,
                     double                      modal_damping,
                     const std::string          &context);

    /** Qf: the flexible modes' coordinates in T (rows: T's columns). */
    const dealii::FullMatrix<double> &
    coordinates() const
    {
      return Qf;
    }

    /** lambda_k = omega_k^2 (1/s^2) of the flexible modes. */
    const std::vector<double> &
    eigenvalues() const
    {
      return lambda;
    }

    /** Damping ratios zeta_k of the flexible modes. */
    const std::vector<double> &
    damping_ratios() const
    {
      return zeta;
    }

    /** X0: the frame origin at t = 0 (length). */
    const dealii::Tensor<1, 3> &
    frame_origin() const
    {
      return origin;
    }

    /** The mode fields Phi_k = sum_j Qf(j, k) T_j on the mesh's DoFs. */
    std::vector<dealii::Vector<double>>
    fields() const;

    /** The reduced model's geometric stiffness cases on the flexible modes: Qf^T K_g,k Qf. */
    std::vector<dealii::FullMatrix<double>>
    geometric_stiffness() const;

  private:
    const ReducedModel        &rom;
    dealii::FullMatrix<double> Qf;
    std::vector<double>        lambda, zeta;
    dealii::Tensor<1, 3>       origin;
  };
} // namespace flexmbd
