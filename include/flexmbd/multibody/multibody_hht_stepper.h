#pragma once

#include <flexmbd/multibody/multibody_hht.h>
#include <flexmbd/time_integration/time_stepper.h>

namespace flexmbd
{
  /**
   * The multibody HHT as a TimeStepper with its fixed step @p h: a step whose Newton iteration
   * fails is reported as a failure with the state left as it was, and the loop retries it
   * halved; after a cutback the steps walk back to the fixed grid. The End time is a whole
   * number of steps (checked with the input), so an increment that the loop shortened by
   * round-off to land on an output time is taken as the fixed step itself.
   */
  class MultibodyHHTStepper : public TimeStepper
  {
  public:
    MultibodyHHTStepper(MultibodyHHT &hht, MultibodyState &state, const double h)
        : hht(hht)
        , state(state)
        , fixed_step(h)
    {
    }

    StepReport
    step(double dt, double wanted) override;
    void
    save(Checkpoint &checkpoint) const override
    {
      hht.save(checkpoint, state);
    }
    void
    load(const Checkpoint &checkpoint) override
    {
      hht.load(checkpoint, state);
    }

  private:
    MultibodyHHT   &hht;
    MultibodyState &state;
    double          fixed_step;
  };
} // namespace flexmbd
