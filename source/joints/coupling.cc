#include <flexmbd/joints/coupling.h>

namespace flexmbd
{
  double
  Coupling::stored_energy(const FieldVector &) const
  {
    return 0.0;
  }

  std::vector<Coupling::PenaltyRow>
  Coupling::penalty_rows() const
  {
    return {};
  }

  bool
  Coupling::has_constant_tangent() const
  {
    return false;
  }

  bool
  Coupling::bounds_stable_increment() const
  {
    return false;
  }

  std::string
  Coupling::explicit_integration_obstacle() const
  {
    return {};
  }
} // namespace flexmbd
