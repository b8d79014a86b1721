#pragma once

#include <deal.II/base/tensor.h>

namespace flexmbd
{
  /**
   * The load that the joints and the moment loads apply to one interface of a body: the
   * resultant force at the interface's mean point and the couple about it, both in the body's
   * frame axes (force: N, moment: N mm in the model's units). The moment is work-conjugate to
   * the face's small rotation theta (frame axes), which enters the vectors the face carries as
   * w(c) = A (c + theta x c) (doc/theory.md Eq. 40).
   */
  struct InterfaceLoad
  {
    dealii::Tensor<1, 3> force, moment;
  };
} // namespace flexmbd
