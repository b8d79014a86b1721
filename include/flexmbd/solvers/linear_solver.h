#pragma once

#include <deal.II/base/point.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>

#include <flexmbd/base/field_vector.h>
#include <flexmbd/solvers/serial_matrix.h>

#include <memory>
#include <string>
#include <vector>

class Amesos_BaseSolver;
class Epetra_CrsMatrix;
class Epetra_LinearProblem;
class Epetra_MultiVector;
class Epetra_Vector;

namespace dealii::TrilinosWrappers
{
  class PreconditionAMG;
}

namespace flexmbd
{
  /**
   * Solves with the system tangent: a sparse direct factorization (Trilinos Amesos KLU or
   * MUMPS; or UMFPACK through deal.II) or a Krylov method (CG for a symmetric tangent, GMRES
   * otherwise) preconditioned by Trilinos ML smoothed-aggregation AMG with the six rigid-body
   * modes as its near-null space. factorize() once per tangent, then solve() as often as
   * needed with the kept factors. Type::automatic (the default) picks KLU or MUMPS from the
   * matrix when its pattern is set up (choose(), automatic_choice()).
   *
   * The matrix is the model's distributed Trilinos matrix (rows owned by the ranks); KLU
   * factorizes it on one rank (Amesos gathers it), MUMPS and the AMG work distributed, UMFPACK
   * runs on one rank only (through a serial copy). The direct solvers' analysis (a
   * fill-reducing ordering from the structure alone) is done once per pattern. The factors
   * therefore depend on the current matrix alone, which a restarted run relies on.
   */
  class LinearSolver
  {
  public:
    /** The solver: sparse direct (KLU, MUMPS, UMFPACK) or AMG-preconditioned Krylov, or
     *  automatic: KLU or MUMPS, whichever automatic_choice() expects to be faster. */
    enum class Type
    {
      automatic,
      klu,
      mumps,
      umfpack,
      cg_amg,
      gmres_amg
    };

    /** The solver's usual name ("KLU", "CG+AMG"), as messages and run_info.json give it. */
    static std::string
    name(Type type);
    /** The type named @p name (one of name()'s). */
    static Type
    parse_type(const std::string &name);

    /**
     * The direct solver that Type::automatic takes for a matrix of @p rows rows: MUMPS from
     * automatic_mumps_rows rows on, KLU below. Measured on the three-bar in Release
     * (doc/benchmarks.md, "The automatic choice"): at 5265 rows (1 x 1 across) the two tie on
     * one rank and KLU is 2.6x faster on two (MUMPS's distributed analysis costs more than it
     * gives); from 14625 rows (2 x 2 across; also 20817 rows of a bar one element thick)
     * MUMPS is faster on one rank and on two, and 5.5x faster at 47385 rows (4 x 4), KLU's
     * fill growing with the section. The ranks therefore do not move the threshold (measured
     * on 1 and 2), nor do the stored entries beyond what the rows say.
     */
    static Type
    automatic_choice(double rows);
    /** The rows from which automatic_choice() takes MUMPS. */
    static constexpr double automatic_mumps_rows = 10000;

    struct Parameters
    {
      Type         type                  = Type::automatic;
      double       relative_tolerance    = 1e-10; ///< Krylov solvers: |r| / |b|
      unsigned int max_iterations        = 5000;  ///< Krylov solvers
      double       aggregation_threshold = 1e-4;  ///< ML's drop tolerance for the aggregation
      unsigned int smoother_sweeps       = 2;     ///< ML's Chebyshev degree
    };

    explicit LinearSolver(const Parameters &parameters);
    ~LinearSolver();

    /** Whether this is an iterative (AMG-preconditioned) solver. */
    bool
    is_iterative() const;

    /**
     * Set the solver up for matrices of @p matrix's size (collective): Type::automatic picks
     * its solver here (automatic_choice() of the rows), again for each new matrix; the other
     * types are kept. factorize() calls it if it was not called.
     */
    void
    choose(const dealii::TrilinosWrappers::SparseMatrix &matrix);

    /** The solver that runs: the one chosen for Type::automatic (Type::automatic before
     *  choose()), else the type asked for. */
    Type
    type() const
    {
      return chosen;
    }
    /** Whether the type was Type::automatic. */
    bool
    is_automatic() const
    {
      return parameters.type == Type::automatic;
    }
    /** What runs, for the log: "KLU", or "Automatic: MUMPS (47385 rows, 3.7 M stored entries,
     *  1 MPI rank)" with the matrix it was chosen for. */
    std::string
    describe() const;

    /**
     * The rigid-body modes for the AMG's near-null space: the location of each owned DoF's
     * support point and its displacement component, in the order of the owned DoFs. Ignored
     * by the direct solvers.
     */
    void
    set_rigid_body_modes(const std::vector<dealii::Point<3>> &location,
                         const std::vector<unsigned int>     &component);

    /** Factorize (direct) or build the preconditioner (AMG) for @p matrix. */
    void
    factorize(const dealii::TrilinosWrappers::SparseMatrix &matrix);

    /** x = A^-1 b with the matrix last factorized (collective). */
    void
    solve(FieldVector &x, const FieldVector &b);

    unsigned int
    n_factorizations() const
    {
      return factorization_count;
    }
    /** Krylov iterations of the last solve (0 for the direct solvers). */
    unsigned int
    last_iterations() const
    {
      return iterations;
    }
    /** Krylov iterations of all solves so far. */
    unsigned long
    total_iterations() const
    {
      return iteration_count;
    }
    /** Krylov solves so far (for the mean iterations per solve). */
    unsigned long
    n_iterative_solves() const
    {
      return iterative_solves;
    }
    /** AMG: DoFs per node block in ML's aggregation (3 when each node's x, y, z are
     *  numbered together, else 1); 0 before the first preconditioner. */
    int
    amg_node_block() const
    {
      return rigid_body_modes ? pde_equations : 0;
    }
    /** Wall seconds spent forming factors or preconditioners, and in solves. */
    double
    factorization_seconds() const
    {
      return factorize_time;
    }
    double
    solve_seconds() const
    {
      return solve_time;
    }
    /** Nonzeros of the last direct factors, L and U together (0 when not known). */
    double
    factor_nonzeros() const
    {
      return fill;
    }

  private:
    void
    factorize_matrix(const dealii::TrilinosWrappers::SparseMatrix &A);
    /** A new pattern: the solvers and vectors that depend on it are rebuilt. */
    void
    set_up_pattern(const dealii::TrilinosWrappers::SparseMatrix &A);
    void
    build_amg();
    void
    solve_system(FieldVector &x, const FieldVector &b);
    void
    solve_iteratively(FieldVector &x, const FieldVector &b);

    Parameters                                    parameters;
    Type                                          chosen;
    double                                        chosen_rows = 0, chosen_nonzeros = 0;
    unsigned int                                  chosen_ranks = 1;
    const dealii::TrilinosWrappers::SparseMatrix *matrix       = nullptr;
    dealii::SparseDirectUMFPACK                   umfpack;
    std::unique_ptr<SerialMatrix>                 umfpack_copy; ///< UMFPACK's input, one rank

    // Trilinos objects, in the order they depend on each other (destroyed in reverse: the
    // solvers go before the matrix they still read).
    const Epetra_CrsMatrix                                    *trilinos_matrix = nullptr;
    std::unique_ptr<Epetra_Vector>                             trilinos_x, trilinos_b;
    std::unique_ptr<Epetra_LinearProblem>                      problem;
    std::unique_ptr<Amesos_BaseSolver>                         direct;
    std::unique_ptr<Epetra_MultiVector>                        rigid_body_modes;
    std::unique_ptr<dealii::TrilinosWrappers::PreconditionAMG> amg;

    const Epetra_CrsMatrix *mapped_matrix  = nullptr;
    long long               mapped_entries = 0;
    bool                    symbolic_done  = false;

    std::vector<dealii::Point<3>> mode_location;
    std::vector<unsigned int>     mode_component;
    int                           pde_equations = 1; ///< DoFs per node block, for ML

    unsigned int  factorization_count = 0;
    unsigned int  iterations          = 0;
    unsigned long iteration_count     = 0;
    unsigned long iterative_solves    = 0;
    double        fill                = 0.0;
    double        factorize_time      = 0.0;
    double        solve_time          = 0.0;
  };
} // namespace flexmbd
