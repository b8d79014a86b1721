#pragma once

#include <flexmbd/base/checkpoint.h>
#include <flexmbd/multibody/multibody_state.h>

#include <string>

namespace flexmbd
{
  /** A MultibodyState in a Checkpoint, under @p prefix: per body R, A and the modal
   *  coordinates, then v, a, lambda and the energy integrals. */
  namespace multibody_checkpoint
  {
    void
    save(Checkpoint &c, const std::string &prefix, const MultibodyState &state);
    /** @p state must have the model's bodies (it is checked against them). */
    void
    load(const Checkpoint &c, const std::string &prefix, MultibodyState &state);
  } // namespace multibody_checkpoint
} // namespace flexmbd
