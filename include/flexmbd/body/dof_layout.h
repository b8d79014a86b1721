#pragma once

#include <deal.II/base/function.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/partitioner.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>

#include <flexmbd/base/field_vector.h>
#include <flexmbd/loads/amplitude.h>

#include <array>
#include <memory>
#include <vector>

namespace flexmbd
{
  /**
   * The degrees of freedom of the bodies: their numbering (Cuthill-McKee), the parallel layout
   * of the fields (owned DoFs, with the ghosts of this rank's cells and of every coupling's
   * DoFs), the sparsity pattern of the matrices (the cells' couplings plus one dense block per
   * coupling), and the prescribed (Dirichlet) motions: which DoFs they fix and their values
   * u_c(X, t) = A(t) g_c(X, t).
   */
  class DofLayout
  {
  public:
    /** The layout of FE @p fe on @p triangulation; @p mapping gives the DoFs' support points
     *  (the reference configuration). Nothing is numbered before distribute(). */
    DofLayout(const dealii::Triangulation<3> &triangulation,
              const dealii::FiniteElement<3> &fe,
              const dealii::Mapping<3>       &mapping);

    /**
     * Prescribe components of u on face @p face: u_c(X, t) = A(t) g_c(X, t) for every c with
     * @p components[c]; @p value has 3 components (a function of x, y, z, t). Before
     * distribute().
     */
    void
    add_prescribed_motion(dealii::types::boundary_id           face,
                          const std::array<bool, 3>           &components,
                          std::shared_ptr<dealii::Function<3>> value,
                          std::shared_ptr<const Amplitude>     amplitude);

    /** Number the DoFs, find the prescribed ones (an InputError if a motion's face has no
     *  boundary faces) and build the partitioner. Call once. */
    void
    distribute();

    /** Add the DoFs of a coupling: ghosts of every rank's fields and a dense sparsity block.
     *  Rebuilds the partitioner. */
    void
    add_coupled_block(const std::vector<unsigned int> &coupled);

    /** The sparsity of the cells and the coupled blocks, its rows distributed to the ranks
     *  that own them. Collective. */
    dealii::DynamicSparsityPattern
    sparsity_pattern() const;
    /** The pattern of the cells' couplings of each displacement component with itself only:
     *  the consistent mass's, a third of the entries of sparsity_pattern() (its matrix
     *  products read a third of the memory). Collective. */
    dealii::DynamicSparsityPattern
    component_sparsity_pattern() const;

    /** Location and component of each owned DoF, in the owned order (the rigid-body modes of
     *  an algebraic multigrid). */
    void
    owned_support_points(std::vector<dealii::Point<3>> &location,
                         std::vector<unsigned int>     &component) const;

    /** Write the prescribed values at time @p t (s) into @p u (other entries untouched). */
    void
    set_prescribed_values(double t, FieldVector &u) const;
    /** Zero the entries of @p r at this rank's prescribed DoFs. */
    void
    zero_prescribed_entries(FieldVector &r) const;
    /** Whether DoF @p i (global index, owned or a ghost) is prescribed. */
    bool
    is_prescribed(dealii::types::global_dof_index i) const
    {
      return prescribed[field_partitioner->global_to_local(i)];
    }
    /** Per local index of the partitioner (owned, then ghosts): prescribed? */
    const std::vector<bool> &
    prescribed_flags() const
    {
      return prescribed;
    }
    /** The local indices of the prescribed DoFs this rank owns. */
    const std::vector<unsigned int> &
    prescribed_owned() const
    {
      return owned_prescribed;
    }

    const dealii::DoFHandler<3> &
    dof_handler() const
    {
      return dofs;
    }
    const dealii::IndexSet &
    owned_dofs() const
    {
      return owned;
    }
    /** Owned DoFs with the ghosts every field needs: the DoFs of this rank's cells and of the
     *  couplings. */
    const std::shared_ptr<const dealii::Utilities::MPI::Partitioner> &
    partitioner() const
    {
      return field_partitioner;
    }
    MPI_Comm
    communicator() const
    {
      return mpi_communicator;
    }

  private:
    struct PrescribedMotion
    {
      std::vector<unsigned int>            dofs; ///< owned by this rank
      std::vector<unsigned int>            components;
      std::vector<dealii::Point<3>>        points;
      std::shared_ptr<dealii::Function<3>> value;
      std::shared_ptr<const Amplitude>     amplitude;
      dealii::types::boundary_id           face;
      std::array<bool, 3>                  mask;
    };

    /** The partitioner with the current couplings' DoFs as ghosts, and the prescribed flags
     *  over its ghosts. */
    void
    build_partitioner();

    const dealii::FiniteElement<3>        &fe;
    const dealii::Mapping<3>              &mapping;
    dealii::DoFHandler<3>                  dofs;
    MPI_Comm                               mpi_communicator;
    dealii::IndexSet                       owned, relevant; ///< relevant: of own cells
    std::vector<std::vector<unsigned int>> coupled_dofs;    ///< dense blocks
    std::shared_ptr<const dealii::Utilities::MPI::Partitioner> field_partitioner;
    std::vector<PrescribedMotion>                              motions;
    std::vector<bool>                                          prescribed;
    std::vector<unsigned int>                                  owned_prescribed;
  };
} // namespace flexmbd
