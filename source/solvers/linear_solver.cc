#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_precondition.h>

#include <flexmbd/base/input_error.h>
#include <flexmbd/base/wall_clock.h>
#include <flexmbd/solvers/linear_solver.h>

#include <algorithm>
#include <array>
#include <map>

#include <Amesos.h>
#include <Amesos_BaseSolver.h>
#include <Amesos_Mumps.h>
#include <Epetra_CrsMatrix.h>
#include <Epetra_LinearProblem.h>
#include <Epetra_Map.h>
#include <Epetra_MpiComm.h>
#include <Epetra_MultiVector.h>
#include <Epetra_Vector.h>
#include <Teuchos_ParameterList.hpp>

namespace flexmbd
{
  LinearSolver::LinearSolver(const Parameters &parameters)
      : parameters(parameters)
  {
    check_input(parameters.type == "UMFPACK" || parameters.type == "KLU" ||
                    parameters.type == "MUMPS" || is_iterative(),
                "Linear solver/Type: unknown '" + parameters.type +
                    "' (use KLU, MUMPS, UMFPACK, CG+AMG or GMRES+AMG)");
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
    return parameters.type == "CG+AMG" || parameters.type == "GMRES+AMG";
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
  LinearSolver::factorize(const dealii::SparseMatrix<double> &A)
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
        throw SolverError("Linear solver: the tangent could not be factorized (" + parameters.type +
                          ": singular?)");
      }
  }

  void
  LinearSolver::set_up_pattern(const dealii::SparsityPattern &pattern)
  {
    direct.reset();
    amg.reset();
    problem.reset();
    rigid_body_modes.reset();
    symbolic_done = false;

    const int n = pattern.n_rows();
    if (!comm)
      comm = std::make_unique<Epetra_MpiComm>(MPI_COMM_SELF);
    map = std::make_unique<Epetra_Map>(n, 0, *comm);
    std::vector<int> row_length(n);
    for (int i = 0; i < n; ++i)
      row_length[i] = pattern.row_length(i);
    // Every entry of the pattern is kept, zeros too: the matrix's structure, and so KLU's
    // ordering, is the pattern's and never depends on the values.
    trilinos_matrix = std::make_unique<Epetra_CrsMatrix>(Copy, *map, row_length.data(), true);
    std::vector<int>    columns;
    std::vector<double> zeros;
    for (int i = 0; i < n; ++i)
      {
        columns.clear();
        for (auto entry = pattern.begin(i); entry != pattern.end(i); ++entry)
          columns.push_back(entry->column());
        zeros.assign(columns.size(), 0.0);
        trilinos_matrix->InsertGlobalValues(i, columns.size(), zeros.data(), columns.data());
      }
    trilinos_matrix->FillComplete();

    // Where each of deal.II's entries (row by row, in its storage order) lives in Trilinos'
    // value array.
    int    *offset  = nullptr;
    int    *indices = nullptr;
    double *values  = nullptr;
    AssertThrow(trilinos_matrix->ExtractCrsDataPointers(offset, indices, values) == 0,
                dealii::ExcMessage("Trilinos matrix without contiguous storage"));
    value_position.resize(pattern.n_nonzero_elements());
    std::size_t        k = 0;
    std::map<int, int> position_of_column;
    const Epetra_Map  &columns_map = trilinos_matrix->ColMap();
    for (int i = 0; i < n; ++i)
      {
        position_of_column.clear();
        for (int p = offset[i]; p < offset[i + 1]; ++p)
          position_of_column[columns_map.GID(indices[p])] = p;
        for (auto entry = pattern.begin(i); entry != pattern.end(i); ++entry)
          value_position[k++] = position_of_column.at(entry->column());
      }
    mapped_pattern = &pattern;
    mapped_entries = pattern.n_nonzero_elements();

    trilinos_x = std::make_unique<Epetra_Vector>(*map);
    trilinos_b = std::make_unique<Epetra_Vector>(*map);
    problem    = std::make_unique<Epetra_LinearProblem>(
        trilinos_matrix.get(), trilinos_x.get(), trilinos_b.get());
  }

  void
  LinearSolver::copy_values(const dealii::SparseMatrix<double> &A)
  {
    int    *offset  = nullptr;
    int    *indices = nullptr;
    double *values  = nullptr;
    trilinos_matrix->ExtractCrsDataPointers(offset, indices, values);
    std::size_t k = 0;
    for (unsigned int i = 0; i < A.m(); ++i)
      for (auto entry = A.begin(i); entry != A.end(i); ++entry)
        values[value_position[k++]] = entry->value();
  }

  void
  LinearSolver::factorize_matrix(const dealii::SparseMatrix<double> &A)
  {
    matrix = &A;
    ++factorization_count;
    if (parameters.type == "UMFPACK")
      {
        umfpack.factorize(A);
        return;
      }
    if (mapped_pattern != &A.get_sparsity_pattern() ||
        mapped_entries != A.get_sparsity_pattern().n_nonzero_elements())
      set_up_pattern(A.get_sparsity_pattern());
    copy_values(A);

    if (is_iterative())
      {
        build_amg();
        return;
      }
    if (!direct)
      {
        Amesos factory;
        direct.reset(
            factory.Create(parameters.type == "KLU" ? "Amesos_Klu" : "Amesos_Mumps", *problem));
        AssertThrow(direct, dealii::ExcMessage("Amesos lacks " + parameters.type));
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
          throw SolverError("Linear solver: the analysis of the tangent failed (" +
                            parameters.type + ")");
        symbolic_done = true;
      }
    if (direct->NumericFactorization() != 0)
      throw SolverError("Linear solver: the tangent could not be factorized (" + parameters.type +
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
    const unsigned int n = trilinos_matrix->NumMyRows();
    if (!rigid_body_modes && mode_location.size() == n)
      {
        // The near-null space of 3D elasticity: three translations and three rotations about
        // the centroid (ML cannot find the rotations from the matrix; deal.II 9.4 passes
        // only constant modes).
        dealii::Point<3> centroid;
        for (const auto &x : mode_location)
          centroid += x / double(n);
        rigid_body_modes = std::make_unique<Epetra_MultiVector>(*map, 6);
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
        pde_equations = blocked ? 3 : 1;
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
  LinearSolver::solve(dealii::Vector<double> &x, const dealii::Vector<double> &b)
  {
    const auto start = std::chrono::steady_clock::now();
    solve_system(x, b);
    solve_time += seconds_since(start);
  }

  void
  LinearSolver::solve_system(dealii::Vector<double> &x, const dealii::Vector<double> &b)
  {
    iterations = 0;
    if (parameters.type == "UMFPACK")
      {
        x = b;
        umfpack.solve(x);
      }
    else if (is_iterative())
      solve_iteratively(x, b);
    else
      {
        std::copy(b.begin(), b.end(), trilinos_b->Values());
        if (direct->Solve() != 0)
          throw SolverError("Linear solver: the solve with the factorized tangent failed (" +
                            parameters.type + ")");
        std::copy(trilinos_x->Values(), trilinos_x->Values() + x.size(), x.begin());
      }
  }

  void
  LinearSolver::solve_iteratively(dealii::Vector<double> &x, const dealii::Vector<double> &b)
  {
    dealii::SolverControl control(parameters.max_iterations,
                                  parameters.relative_tolerance * b.l2_norm());
    x = 0.0;
    try
      {
        if (parameters.type == "CG+AMG")
          {
            dealii::SolverCG<dealii::Vector<double>> cg(control);
            cg.solve(*matrix, x, b, *amg);
          }
        else
          {
            // GMRES for tangents that are not symmetric (Nitsche joints, follower loads).
            dealii::SolverGMRES<dealii::Vector<double>> gmres(
                control, dealii::SolverGMRES<dealii::Vector<double>>::AdditionalData(100));
            gmres.solve(*matrix, x, b, *amg);
          }
      }
    catch (const dealii::SolverControl::NoConvergence &e)
      {
        throw SolverError("Linear solver: " + parameters.type + " did not converge in " +
                          std::to_string(e.last_step) + " iterations (residual " +
                          std::to_string(e.last_residual) +
                          "); raise Linear solver/Maximum iterations or use KLU");
      }
    iterations = control.last_step();
    iteration_count += iterations;
    ++iterative_solves;
  }
} // namespace flexmbd
