#include <deal.II/lac/dynamic_sparsity_pattern.h>

#include <flexmbd/base/input_error.h>
#include <flexmbd/solvers/serial_matrix.h>

#include <Epetra_CrsMatrix.h>
#include <Epetra_Map.h>

namespace flexmbd
{
  namespace
  {
    /** Calls @p f(row, column, value) for every stored entry of @p source (one rank: the
     *  local rows are the global ones). Epetra's row views: deal.II's iterators copy a
     *  row for every entry they visit (and for end()), which costs the square of the row
     *  length. */
    template <typename F>
    void
    for_each_entry(const dealii::TrilinosWrappers::SparseMatrix &source, const F &f)
    {
      const Epetra_CrsMatrix &epetra  = source.trilinos_matrix();
      const Epetra_Map       &rows    = epetra.RowMap();
      const Epetra_Map       &columns = epetra.ColMap();
      for (int row = 0; row < epetra.NumMyRows(); ++row)
        {
          int     length;
          double *values;
          int    *indices;
          epetra.ExtractMyRowView(row, length, values, indices);
          const auto i = static_cast<unsigned int>(rows.GID(row));
          for (int k = 0; k < length; ++k)
            f(i, static_cast<unsigned int>(columns.GID(indices[k])), values[k]);
        }
    }
  } // namespace

  SerialMatrix::SerialMatrix(const dealii::TrilinosWrappers::SparseMatrix &source)
  {
    AssertThrow(source.local_size() == source.m(),
                dealii::ExcMessage("a serial copy of a matrix that is distributed"));
    dealii::DynamicSparsityPattern dsp(source.m(), source.n());
    for_each_entry(source,
                   [&](const unsigned int i, const unsigned int j, double) { dsp.add(i, j); });
    pattern.copy_from(dsp);
    copy.reinit(pattern);
    update(source);
  }

  void
  SerialMatrix::update(const dealii::TrilinosWrappers::SparseMatrix &source)
  {
    for_each_entry(source, [&](const unsigned int i, const unsigned int j, const double value) {
      copy.set(i, j, value);
    });
  }
} // namespace flexmbd
