#include <flexmbd/base/input_error.h>
#include <flexmbd/rom/attached_frame_modes.h>
#include <flexmbd/rom/orthonormal_modes.h>

#include <algorithm>
#include <cmath>

namespace flexmbd
{
  using namespace dealii;

  AttachedFrameModes::AttachedFrameModes(const FullMatrix<double> &M_hat,
                                         const FullMatrix<double> &K_hat,
                                         const unsigned int        frame_interface)
  {
    const unsigned int m = M_hat.m();
    AssertDimension(K_hat.m(), m);
    Assert(6 * frame_interface + 6 <= m, ExcIndexRange(frame_interface, 0, m / 6));
    // The columns of T that keep the frame interface's coordinates at 0.
    std::vector<unsigned int> kept;
    for (unsigned int j = 0; j < m; ++j)
      if (j < 6 * frame_interface || j >= 6 * frame_interface + 6)
        kept.push_back(j);
    const unsigned int n = kept.size();
    check_input(n > 0,
                "a body attached to its only interface without normal modes has no "
                "flexible modes");
    FullMatrix<double> A(n, n), B(n, n), V;
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < n; ++j)
        {
          // Symmetric up to round-off: make it exactly so for the eigensolver.
          A(i, j) = 0.5 * (K_hat(kept[i], kept[j]) + K_hat(kept[j], kept[i]));
          B(i, j) = 0.5 * (M_hat(kept[i], kept[j]) + M_hat(kept[j], kept[i]));
        }
    orthonormal_modes(A, B, lambda, V);
    Q.reinit(m, n);
    for (unsigned int k = 0; k < n; ++k)
      for (unsigned int i = 0; i < n; ++i)
        Q(kept[i], k) = V(i, k);
    check_input(lambda.front() > 0.0,
                "the body clamped at its frame interface still has a rigid motion (lowest "
                "eigenvalue " +
                    std::to_string(lambda.front()) + ")");
  }

  std::vector<double>
  AttachedFrameModes::frequencies() const
  {
    std::vector<double> f;
    for (const double l : lambda)
      f.push_back(std::sqrt(std::max(l, 0.0)) / (2.0 * M_PI));
    return f;
  }
} // namespace flexmbd
