#include <deal.II/lac/dynamic_sparsity_pattern.h>

#include <flexmbd/base/input_error.h>
#include <flexmbd/solvers/serial_matrix.h>

namespace flexmbd
{
  SerialMatrix::SerialMatrix(const dealii::TrilinosWrappers::SparseMatrix &source)
  {
    AssertThrow(source.local_size() == source.m(),
                dealii::ExcMessage("a serial copy of a matrix that is distributed"));
    dealii::DynamicSparsityPattern dsp(source.m(), source.n());
    for (unsigned int i = 0; i < source.m(); ++i)
      for (auto entry = source.begin(i); entry != source.end(i); ++entry)
        dsp.add(i, entry->column());
    pattern.copy_from(dsp);
    copy.reinit(pattern);
    update(source);
  }

  void
  SerialMatrix::update(const dealii::TrilinosWrappers::SparseMatrix &source)
  {
    for (unsigned int i = 0; i < source.m(); ++i)
      for (auto entry = source.begin(i); entry != source.end(i); ++entry)
        copy.set(i, entry->column(), entry->value());
  }
} // namespace flexmbd
