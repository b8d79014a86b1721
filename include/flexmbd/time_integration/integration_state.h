#pragma once

#include <flexmbd/base/field_vector.h>

namespace flexmbd
{
  /** The state of a second-order system at one time. */
  struct IntegrationState
  {
    double      time = 0.0;
    FieldVector u, v, a;
  };

  /**
   * The energy account since t = 0 (model units, mJ in the examples), Abaqus' names:
   * E_total = E_kin + E_int + E_joint + E_visc + E_damp - W_ext (doc/theory.md Eq. 20; the
   * history.csv columns of doc/outputs.md).
   */
  struct EnergyAccount
  {
    double external_work       = 0.0; ///< W_ext, reactions of prescribed motions included
    double kinetic             = 0.0; ///< E_kin
    double internal            = 0.0; ///< E_int, strain energy
    double joint               = 0.0; ///< E_joint, stored in joint penalties
    double viscous_dissipation = 0.0; ///< E_visc, bulk viscosity (explicit)
    double damping_dissipation = 0.0; ///< E_damp, Rayleigh damping

    double
    total() const
    {
      return kinetic + internal + joint + viscous_dissipation + damping_dissipation - external_work;
    }
  };
} // namespace flexmbd
