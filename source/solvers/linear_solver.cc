#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_precondition.h>

#include <flexmbd/base/input_error.h>
#include <flexmbd/base/named_choice.h>
#include <flexmbd/base/wall_clock.h>
#include <flexmbd/solvers/linear_solver.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include <Amesos.h>
#include <Amesos_BaseSolver.h>
#include <Amesos_Mumps.h>
#include <Epetra_CrsMatrix.h>
#include <Epetra_LinearProblem.h>
#include <Epetra_Map.h>
#include <Epetra_MultiVector.h>
#include <Epetra_Vector.h>
#include <Teuchos_ParameterList.hpp>

namespace flexmbd
{
  namespace
  {
    using Type = LinearSolver::Type;
    constexpr NamedChoices<Type, 6> type_names{{{Type::automatic, "Automatic"},
                                                {Type::klu, "KLU"},
                                                {Type::mumps, "MUMPS"},
                                                {Type::umfpack, "UMFPACK"},
                                                {Type::cg_amg, "CG+AMG"},
                                                {Type::gmres_amg, "GMRES+AMG"}}};
  } // namespace

  std::string
  LinearSolver::name(const Type type)
  {
    return choice_name(type_names, type);
  }

  LinearSolver::Type
  LinearSolver::parse_type(const std::string &name)
  {
    return parse_choice(type_names, name);
  }

  LinearSolver::Type
  LinearSolver::automatic_choice(const double rows)
  {
    return rows >= automatic_mumps_rows ? Type::mumps : Type::klu;
  }

  LinearSolver::LinearSolver(const Parameters &parameters)
      : parameters(parameters)
      , chosen(parameters.type)
  {
  }

  void
  LinearSolver::choose(const dealii::TrilinosWrappers::SparseMatrix &A)
  {
    if (!is_automatic())
      return;
    chosen_rows     = A.m();
    chosen_nonzeros = A.n_nonzero_elements();
    chosen_ranks    = dealii::Utilities::MPI::n_mpi_processes(A.get_mpi_communicator());
    const Type type = automatic_choice(chosen_rows);
    if (type != chosen)
      mapped_matrix = nullptr; // set up again for the new solver
    chosen = type;
  }

  std::string
  LinearSolver::describe() const
  {
    if (!is_automatic())
      return name(chosen);
    std::ostringstream text;
    text << name(Type::automatic) << ": " << name(chosen) << " (" << std::llround(chosen_rows)
         << " rows, " << std::setprecision(3) << chosen_nonzeros / 1e6 << " M stored entries, "
         << chosen_ranks << " MPI rank" << (chosen_ranks == 1 ? "" : "s") << ")";
    return text.str();
  }

  // Out of line: the Trilinos types are complete here only.
  LinearSolver::~LinearSolver()
  {
    amg.reset();
    direct.reset(); // MUMPS's destructor still reads the matrix
  }

  bool
  LinearSolver::is_iterative() const
  {
    return chosen == Type::cg_amg || chosen == Type::gmres_amg;
  }

  void
  LinearSolver::set_rigid_body_modes(const std::vector<dealii::Point<3>> &location,
                                     const std::vector<unsigned int>     &component)
  {
    AssertDimension(location.size(), component.size());
    mode_location  = location;
    mode_component = component;
    rigid_body_modes.reset(); // rebuilt on the next factorization
  }

  void
  LinearSolver::factorize(const dealii::TrilinosWrappers::SparseMatrix &A)
  {
    // A singular tangent (a mechanism, an inverted element) is the increment's failure, not
    // the run's: the integrator cuts back.
    const auto start = std::chrono::steady_clock::now();
    try
      {
        factorize_matrix(A);
        factorize_time += seconds_since(start);
      }
    catch (const SolverError &)
      {
        throw;
      }
    catch (const std::exception &)
      {
        throw SolverError("Linear solver: the tangent could not be factorized (" + name(chosen) +
                          ": singular?)");
      }
  }

  void
  LinearSolver::set_up_pattern(const dealii::TrilinosWrappers::SparseMatrix &A)
  {
    direct.reset();
    amg.reset();
    problem.reset();
    rigid_body_modes.reset();
    umfpack_copy.reset();
    symbolic_done = false;

    // The model's matrix itself is factorized: Amesos reads it through the problem, and the
    // structure (every entry of the pattern, zeros too) never depends on the values.
    trilinos_matrix = &A.trilinos_matrix();
    mapped_matrix   = trilinos_matrix;
    mapped_entries  = A.n_nonzero_elements();
    trilinos_x      = std::make_unique<Epetra_Vector>(trilinos_matrix->DomainMap());
    trilinos_b      = std::make_unique<Epetra_Vector>(trilinos_matrix->RangeMap());
    problem         = std::make_unique<Epetra_LinearProblem>(
        const_cast<Epetra_CrsMatrix *>(trilinos_matrix), trilinos_x.get(), trilinos_b.get());
  }

  void
  LinearSolver::factorize_matrix(const dealii::TrilinosWrappers::SparseMatrix &A)
  {
    if (chosen == Type::automatic)
      choose(A);
    matrix = &A;
    ++factorization_count;
    if (mapped_matrix != &A.trilinos_matrix() ||
        mapped_entries != static_cast<long long>(A.n_nonzero_elements()))
      set_up_pattern(A);
    if (chosen == Type::umfpack)
      {
        check_input(A.local_size() == A.m(),
                    "UMFPACK runs on one MPI rank; with several use MUMPS, KLU or CG+AMG");
        if (!umfpack_copy)
          umfpack_copy = std::make_unique<SerialMatrix>(A);
        else
          umfpack_copy->update(A);
        umfpack.factorize(umfpack_copy->matrix());
        return;
      }

    if (is_iterative())
      {
        build_amg();
        return;
      }
    if (!direct)
      {
        Amesos factory;
        direct.reset(factory.Create(chosen == Type::klu ? "Amesos_Klu" : "Amesos_Mumps", *problem));
        AssertThrow(direct, dealii::ExcMessage("Amesos lacks " + name(chosen)));
        // MUMPS's analysis would otherwise permute columns by the values (ICNTL(6) = 7, a
        // maximum transversal). Without it the analysis is structural, like KLU's, and is
        // kept for the pattern; the mass term keeps the tangent's diagonal strong, and the
        // scaling is still computed from each matrix, in its factorization.
        if (auto *mumps = dynamic_cast<Amesos_Mumps *>(direct.get()))
          mumps->SetICNTL(6, 0);
      }
    // KLU (left-looking, no supernodes: fast for the thin bars' small fill) and MUMPS
    // (multifrontal) both order by the structure alone, so the analysis is done once per
    // pattern: the factors depend on the current matrix only.
    if (!symbolic_done)
      {
        if (direct->SymbolicFactorization() != 0)
          throw SolverError("Linear solver: the analysis of the tangent failed (" + name(chosen) +
                            ")");
        symbolic_done = true;
      }
    if (direct->NumericFactorization() != 0)
      throw SolverError("Linear solver: the tangent could not be factorized (" + name(chosen) +
                        ": singular?)");
    if (auto *mumps = dynamic_cast<Amesos_Mumps *>(direct.get()))
      {
        // INFOG(29): entries in the factors; negative: millions.
        const int entries = mumps->GetINFOG()[28];
        fill              = entries >= 0 ? entries : -1e6 * entries;
      }
  }

  void
  LinearSolver::build_amg()
  {
    const unsigned int n    = trilinos_matrix->NumMyRows();
    const MPI_Comm     comm = matrix->get_mpi_communicator();
    if (!rigid_body_modes && mode_location.size() == n)
      {
        // The near-null space of 3D elasticity: three translations and three rotations about
        // the centroid (ML cannot find the rotations from the matrix; deal.II 9.4 passes
        // only constant modes).
        dealii::Tensor<1, 3> sum;
        for (const auto &x : mode_location)
          sum += x;
        for (unsigned int d = 0; d < 3; ++d)
          sum[d] = dealii::Utilities::MPI::sum(sum[d], comm);
        const dealii::Point<3> centroid(sum / double(matrix->m()));
        rigid_body_modes = std::make_unique<Epetra_MultiVector>(trilinos_matrix->RowMap(), 6);
        for (unsigned int i = 0; i < n; ++i)
          {
            const unsigned int         c = mode_component[i];
            const dealii::Tensor<1, 3> r = mode_location[i] - centroid;
            (*rigid_body_modes)[c][i]    = 1.0;
            // rotation about axis k: (e_k x r)_c
            for (unsigned int k = 0; k < 3; ++k)
              {
                const unsigned int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
                double             value = 0.0;
                if (c == k1)
                  value = -r[k2];
                else if (c == k2)
                  value = r[k1];
                (*rigid_body_modes)[3 + k][i] = value;
              }
          }
        // ML aggregates node blocks of "PDE equations" consecutive rows; that needs each
        // node's x, y, z to be numbered together (as Cuthill–McKee usually leaves them).
        bool blocked = n % 3 == 0;
        for (unsigned int i = 0; blocked && i < n; i += 3)
          blocked = mode_component[i] == 0 && mode_component[i + 1] == 1 &&
                    mode_component[i + 2] == 2 && mode_location[i] == mode_location[i + 1] &&
                    mode_location[i] == mode_location[i + 2];
        pde_equations = dealii::Utilities::MPI::min(blocked ? 3 : 1, comm);
      }

    dealii::TrilinosWrappers::PreconditionAMG::AdditionalData data;
    data.elliptic              = true; // smoothed aggregation, Chebyshev smoother
    data.higher_order_elements = true;
    data.n_cycles              = 1;
    data.aggregation_threshold = parameters.aggregation_threshold;
    data.smoother_sweeps       = parameters.smoother_sweeps;
    Teuchos::ParameterList              list;
    std::unique_ptr<Epetra_MultiVector> no_constant_modes;
    data.set_parameters(list, no_constant_modes, *trilinos_matrix);
    if (rigid_body_modes)
      {
        list.set("null space: type", "pre-computed");
        list.set("null space: dimension", rigid_body_modes->NumVectors());
        list.set("null space: vectors", rigid_body_modes->Values());
        list.set("PDE equations", pde_equations);
      }
    amg.reset();
    amg = std::make_unique<dealii::TrilinosWrappers::PreconditionAMG>();
    amg->initialize(*trilinos_matrix, list);
  }

  void
  LinearSolver::solve(FieldVector &x, const FieldVector &b)
  {
    const auto start = std::chrono::steady_clock::now();
    solve_system(x, b);
    solve_time += seconds_since(start);
  }

  void
  LinearSolver::solve_system(FieldVector &x, const FieldVector &b)
  {
    iterations         = 0;
    const auto n_owned = b.locally_owned_size();
    if (chosen == Type::umfpack)
      {
        dealii::Vector<double> serial(b.begin(), b.begin() + n_owned);
        umfpack.solve(serial);
        std::copy(serial.begin(), serial.end(), x.begin());
      }
    else if (is_iterative())
      solve_iteratively(x, b);
    else
      {
        // The owned entries are the Epetra vectors' local entries, in the same order.
        std::copy(b.begin(), b.begin() + n_owned, trilinos_b->Values());
        if (direct->Solve() != 0)
          throw SolverError("Linear solver: the solve with the factorized tangent failed (" +
                            name(chosen) + ")");
        std::copy(trilinos_x->Values(), trilinos_x->Values() + n_owned, x.begin());
      }
  }

  void
  LinearSolver::solve_iteratively(FieldVector &x, const FieldVector &b)
  {
    dealii::SolverControl control(parameters.max_iterations,
                                  parameters.relative_tolerance * b.l2_norm());
    x = 0.0;
    try
      {
        if (chosen == Type::cg_amg)
          {
            dealii::SolverCG<FieldVector> cg(control);
            cg.solve(*matrix, x, b, *amg);
          }
        else
          {
            // GMRES for tangents that are not symmetric (Nitsche joints, follower loads).
            dealii::SolverGMRES<FieldVector> gmres(
                control, dealii::SolverGMRES<FieldVector>::AdditionalData(100));
            gmres.solve(*matrix, x, b, *amg);
          }
      }
    catch (const dealii::SolverControl::NoConvergence &e)
      {
        throw SolverError("Linear solver: " + name(chosen) + " did not converge in " +
                          std::to_string(e.last_step) + " iterations (residual " +
                          std::to_string(e.last_residual) +
                          "); allow more iterations or use a direct solver (KLU)");
      }
    iterations = control.last_step();
    iteration_count += iterations;
    ++iterative_solves;
  }
} // namespace flexmbd
