#pragma once

#include <deal.II/lac/trilinos_sparse_matrix.h>

#include <flexmbd/base/field_vector.h>

#include <string>
#include <vector>

namespace flexmbd
{
  /**
   * What the bodies' model (SolidModel) needs of anything that couples DoFs beyond the cells:
   * the joints of joints/ and the face loads of loads/ that follow the motion. Each reads the
   * displacement of a few faces (through their Attachment) and adds a force and its tangent
   * over the DoFs it names, which the model's sparsity holds as one dense block and every
   * rank's fields hold as ghosts.
   *
   * It lives in joints/, the lowest of the modules that implement it (loads/ already builds on
   * joints/' Attachment), so body/ sees this interface only and joints/ and loads/ never see
   * body/.
   */
  class Coupling
  {
  public:
    virtual ~Coupling() = default;

    /** A linear functional g(u) = sum_i c_i u_i of the faces' DoFs held by a penalty: the
     *  potential kappa/2 g^2, a constant tangent kappa c c^T. */
    struct PenaltyRow
    {
      std::vector<std::pair<unsigned int, double>> entries; ///< (DoF, c_i)
      double                                       kappa;
    };

    /** The DoFs it couples: a dense block of the tangent's sparsity, and ghosts of the
     *  fields on every rank. */
    virtual std::vector<unsigned int>
    dofs() const = 0;

    /**
     * Add its force at time @p t (s) and displacement @p u (with the ghosts of dofs()):
     * the gradient of a stored potential (a joint's penalty) to @p internal, a load (a
     * follower moment, a motion driver) to @p external, so that the energy balance counts it
     * as stored energy or as external work.
     */
    virtual void
    add_force(double             t,
              const FieldVector &u,
              FieldVector       &internal,
              FieldVector       &external) const = 0;

    /** The energy it stores at @p u (force length): a penalty's; zero for a load, whose
     *  work is part of W_ext. */
    virtual double
    stored_energy(const FieldVector &u) const;

    /** A += c d(f_internal - f_external)/du at (t, u) (entries within the dense block over
     *  dofs()). */
    virtual void
    add_tangent(double                                  t,
                const FieldVector                      &u,
                double                                  c,
                dealii::TrilinosWrappers::SparseMatrix &A) const = 0;

    /** The penalties whose constant tangents are part of its own (a joint's; a Nitsche joint's
     *  penalty part): what a preconditioner that turns the bodies' tangents must know of it
     *  (doc/theory.md Sec. 4.4). Default: none. */
    virtual std::vector<PenaltyRow>
    penalty_rows() const;

    /** Whether its tangent is the same at every (t, u) when the bodies' stress is linear in
     *  u: a geometrically linear model may then keep its factorized tangent. Default: no
     *  (a load that follows the motion or varies in time). */
    virtual bool
    has_constant_tangent() const;

    /** Whether its tangent is a penalty stiffness that bounds the explicit stable increment
     *  (doc/theory.md, Eq. 27): it then enters the couplings' frequency estimate. Default:
     *  no. */
    virtual bool
    bounds_stable_increment() const;

    /** Why the explicit central differences cannot integrate it, in physical terms; empty if
     *  they can. */
    virtual std::string
    explicit_integration_obstacle() const;
  };
} // namespace flexmbd
