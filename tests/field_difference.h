#pragma once

// The unit tests' measure of how far one field of forces is from another.
#include <flexmbd/base/field_vector.h>

namespace test
{
  /** max |a - reference| / max |reference|. */
  inline double
  relative_difference(const flexmbd::FieldVector &a, const flexmbd::FieldVector &reference)
  {
    flexmbd::FieldVector d(a);
    d -= reference;
    return d.linfty_norm() / reference.linfty_norm();
  }
} // namespace test
