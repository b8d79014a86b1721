#pragma once

#include <deal.II/base/tensor.h>

#include <flexmbd/time_integration/integration_state.h>

namespace flexmbd
{
  using dealii::Tensor;

  /**
   * What the standard history columns are computed from, whatever the model is made of: the
   * FE model's fields or the multibody model's frames and modes. ModelHistory asks for each
   * quantity by index (probe i, station i, ...) in the order of its HistoryLayout.
   */
  class HistorySource
  {
  public:
    /** A probe at the current state: position, displacement, velocity. */
    struct ProbeValue
    {
      Tensor<1, 3> position, displacement, velocity;
    };
    /** A joint at the current state; the angle may jump by 2 pi (ModelHistory unwraps it). */
    struct JointValue
    {
      double       angle = 0.0, gap = 0.0, tilt = 0.0;
      Tensor<1, 3> force; ///< reaction force on the joint's first face
      double       tilt_moment = 0.0;
    };

    virtual ~HistorySource() = default;

    /** Called once before the columns of a row are read (the FE source gathers the ghost
     *  entries of its fields here, collectively). */
    virtual void
    begin_row() const
    {
    }

    virtual double
    time() const = 0;
    virtual EnergyAccount
    energies() const = 0;
    virtual ProbeValue
    probe(unsigned int i) const = 0;
    /** The largest von Mises stress over station i's section. */
    virtual double
    station_von_mises(unsigned int i) const = 0;
    virtual JointValue
    joint(unsigned int i) const = 0;
    /** Moment that motion driver i applies (force x length). */
    virtual double
    driver_moment(unsigned int i) const = 0;
  };
} // namespace flexmbd
