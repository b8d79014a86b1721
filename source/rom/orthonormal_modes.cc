#include <deal.II/lac/lapack_full_matrix.h>

#include <flexmbd/rom/orthonormal_modes.h>

#include <algorithm>
#include <numeric>

namespace flexmbd
{
  using namespace dealii;

  void
  orthonormal_modes(const FullMatrix<double> &K,
                    const FullMatrix<double> &M,
                    std::vector<double>      &lambda,
                    FullMatrix<double>       &Q)
  {
    const unsigned int       m = K.m();
    LAPACKFullMatrix<double> A(m, m), B(m, m);
    A = K;
    B = M;
    std::vector<Vector<double>> vectors(m, Vector<double>(m));
    A.compute_generalized_eigenvalues_symmetric(B, vectors);
    std::vector<unsigned int> order(m);
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](unsigned int x, unsigned int y) {
      return A.eigenvalue(x).real() < A.eigenvalue(y).real();
    });
    lambda.clear();
    Q.reinit(m, m);
    for (unsigned int k = 0; k < m; ++k)
      {
        lambda.push_back(A.eigenvalue(order[k]).real());
        for (unsigned int i = 0; i < m; ++i)
          Q(i, k) = vectors[order[k]][i];
      }
  }
} // namespace flexmbd
