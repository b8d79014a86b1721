#pragma once

// A HistorySource for unit tests at a settable time, with zero energies, stations, joints and
// driver moments: a test overrides only the quantities it checks.

#include <flexmbd/postprocessing/history_source.h>

namespace test
{
  struct HistorySourceStub : flexmbd::HistorySource
  {
    double t = 0.0;
    double
    time() const override
    {
      return t;
    }
    flexmbd::EnergyAccount
    energies() const override
    {
      return flexmbd::EnergyAccount();
    }
    ProbeValue
    probe(const unsigned int) const override
    {
      return ProbeValue();
    }
    double
    station_von_mises(const unsigned int) const override
    {
      return 0.0;
    }
    JointValue
    joint(const unsigned int) const override
    {
      return JointValue();
    }
    double
    driver_moment(const unsigned int) const override
    {
      return 0.0;
    }
  };
} // namespace test
