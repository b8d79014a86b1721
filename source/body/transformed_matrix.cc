#include <deal.II/base/exceptions.h>

#include <flexmbd/body/transformed_matrix.h>

#include <EpetraExt_MatrixMatrix.h>

namespace flexmbd
{
  std::unique_ptr<Epetra_CrsMatrix>
  transformed_matrix(const Epetra_CrsMatrix &T, const Epetra_CrsMatrix &K)
  {
    Epetra_CrsMatrix KT(Copy, K.RowMap(), 0);
    auto             result = std::make_unique<Epetra_CrsMatrix>(Copy, T.DomainMap(), 0);
    AssertThrow(EpetraExt::MatrixMatrix::Multiply(K, false, T, false, KT) == 0 &&
                    EpetraExt::MatrixMatrix::Multiply(T, true, KT, false, *result) == 0,
                dealii::ExcMessage("EpetraExt: the product T^T K T failed"));
    return result;
  }
} // namespace flexmbd
