#pragma once

#include <deal.II/base/quadrature.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>

#include <flexmbd/base/field_vector.h>
#include <flexmbd/kinematics/kinematics_kernel.h>
#include <flexmbd/materials/material.h>
#include <flexmbd/time_integration/second_order_system.h>

#include <map>
#include <set>
#include <vector>

namespace flexmbd
{
  /**
   * The assembled cell loop of the implicit schemes: the internal force f_int(u), the
   * stiffness-proportional damping force and the strain energy over this rank's cells, and
   * optionally the tangent c_mat K_mat + c_geo K_geo, formed node block by node block
   * (doc/theory.md, Eq. 11) at a third of the operations of the DoF-by-DoF product. Cells
   * are processed in parallel (deal.II's WorkStream); an Updated-Lagrangian kernel is
   * evaluated through the Eulerian mapping of the current displacement, so the triangulation
   * never moves.
   */
  class CellAssembly
  {
  public:
    /** The weights of the tangent's two parts. */
    struct TangentWeights
    {
      double material  = 0.0; ///< c_mat, of the material part g_a . A^ce g_b
      double geometric = 0.0; ///< c_geo, of the geometric part delta_ce g_a . S g_b
    };

    /** @p stiffness_damping is beta_R (s) of the viscous stress; @p materials maps a cell's
     *  material id to its material. */
    CellAssembly(const dealii::DoFHandler<3>                                  &dofs,
                 const dealii::FiniteElement<3>                               &fe,
                 const dealii::Mapping<3>                                     &reference_mapping,
                 const dealii::Quadrature<3>                                  &quadrature,
                 const std::map<dealii::types::material_id, const Material *> &materials,
                 const KinematicsKernel                                       &kernel,
                 double                                                        stiffness_damping);

    /**
     * Add over this rank's cells: forces.internal += f_int(u), forces.damping += the
     * stiffness-proportional damping force at v, forces.strain_energy += E_int, and, with a
     * @p matrix, matrix += the tangent with @p weights. @p u and @p v carry their ghosts;
     * an empty @p v is a zero velocity. Compresses the force vectors (not the matrix) and
     * sums the energy over the ranks. An element that inverts on any rank is a SolverError
     * on every rank. Collective.
     */
    void
    assemble(const FieldVector                      &u,
             const FieldVector                      &v,
             const TangentWeights                   &weights,
             SystemForces                           &forces,
             dealii::TrilinosWrappers::SparseMatrix *matrix);

    /** Leave out the cells of the bodies @p ids from now on (substructures: their forces
     *  are their modes'). */
    void
    skip_bodies(const std::set<dealii::types::material_id> &ids)
    {
      skipped = ids;
    }

  private:
    const dealii::DoFHandler<3>                                  &dofs;
    const dealii::FiniteElement<3>                               &fe;
    const dealii::Mapping<3>                                     &reference_mapping;
    const dealii::Quadrature<3>                                  &quadrature;
    const std::map<dealii::types::material_id, const Material *> &materials;
    const KinematicsKernel                                       &kernel;
    double                                                        beta_R;
    std::vector<unsigned int> component; ///< per cell DoF: its component
    std::vector<unsigned int> node_of;   ///< per cell DoF: its node
    std::vector<unsigned int> node_dof;  ///< node a's DoF of component c: node_dof[3 a + c]
    FieldVector               current_displacement; ///< for the Eulerian mapping (UL)
    std::set<dealii::types::material_id> skipped;   ///< bodies whose cells are left out
  };
} // namespace flexmbd
