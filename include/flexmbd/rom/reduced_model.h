#pragma once

#include <deal.II/base/point.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <string>
#include <vector>

namespace flexmbd
{
  /**
   * A Craig–Bampton body as the multibody solver reads it (doc/formats.md): reduced once from
   * the FE mesh, written to an HDF5 file, read back in later runs (the analog of an MNF).
   * Holds the reduced matrices over T = [Psi Phi], their orthonormalization (Q, lambda), the
   * interfaces (name, reference point, axes), the basis vectors themselves over the body's DoFs
   * of the same mesh (for recovering displacements and stresses), and provenance.
   */
  struct ReducedModel
  {
    std::string                         body; ///< the body's name in the .prm
    std::string                         mesh; ///< mesh file it was reduced from
    double                              youngs_modulus = 0, poissons_ratio = 0, density = 0;
    unsigned int                        degree   = 2;
    unsigned int                        n_dofs   = 0; ///< of the FE model the basis lives on
    unsigned int                        n_normal = 0; ///< fixed-interface modes
    std::vector<std::string>            interface_names;
    std::vector<dealii::Point<3>>       reference_points;
    std::vector<dealii::Point<3>>       axes, inplane_axes;
    dealii::FullMatrix<double>          reduced_mass, reduced_stiffness; ///< (b + N)^2, over T
    dealii::FullMatrix<double>          modal_transformation;            ///< Q, columns: modes
    std::vector<double>                 modal_eigenvalues;               ///< lambda_k (1/s^2)
    std::vector<double>                 fixed_interface_frequencies;     ///< Hz
    std::vector<dealii::Vector<double>> basis;                           ///< T's columns
    /** Modal damping ratio of each orthonormal mode (0 for the rigid ones). */
    std::vector<double> modal_damping;
    /** Stress stations on the body and, per station, the small-strain stress shapes
     *  C_0 : sym(grad t_k) of every basis vector t_k at the section's samples: row k holds
     *  (s_xx, s_yy, s_zz, s_xy, s_xz, s_yz) of sample 0, then of sample 1, ... */
    std::vector<std::string>                station_names;
    std::vector<dealii::FullMatrix<double>> station_stresses;
    /** The geometric stiffness of the unit load cases (GeometricStiffness), over T; empty when
     *  the file is of format 1 (written before stiffening existed). */
    std::vector<std::string>                geometric_load_cases;
    std::vector<dealii::FullMatrix<double>> geometric_stiffness;
    /** Format of the file it was read from (written files are always the newest). */
    int file_format_version = 0;

    unsigned int
    n_boundary() const
    {
      return 6 * interface_names.size();
    }
    unsigned int
    size() const
    {
      return reduced_mass.m();
    }

    /**
     * Check that this reduced model can stand for body @p body of an FE model with @p n_dofs
     * DoFs of degree @p degree and the material (E, nu, rho), and that its sizes agree with
     * each other (a foreign or damaged file); throws an InputError saying what differs.
     */
    void
    check_matches(const std::string &body,
                  unsigned int       n_dofs,
                  unsigned int       degree,
                  double             youngs_modulus,
                  double             poissons_ratio,
                  double             density) const;

    /** Index of the interface @p face, or -1. */
    int
    find_interface(const std::string &face) const;

    /** The interfaces' names, comma-separated (for messages). */
    std::string
    interface_list() const;

    /** Write to @p file (HDF5), replacing it atomically (temporary file + rename). */
    void
    save(const std::string &file) const;

    /** Read @p file; a missing, unreadable or inconsistent file is an InputError naming it. */
    static ReducedModel
    load(const std::string &file);
  };
} // namespace flexmbd
