#pragma once

#include <flexmbd/base/checkpoint.h>
#include <flexmbd/time_integration/integration_state.h>
#include <flexmbd/time_integration/second_order_system.h>

#include <string>

namespace flexmbd
{
  /** The parts of an integrator's state in a Checkpoint, each under @p prefix. */
  namespace state_checkpoint
  {
    void
    save(Checkpoint &c, const std::string &prefix, const IntegrationState &state);
    /** An InputError when the state under @p prefix was written on another number of MPI
     *  ranks than @p comm has (the DoF numbering is the partition's). A restart checks this
     *  before it touches the outputs. */
    void
    check_ranks(const Checkpoint &c, const std::string &prefix, MPI_Comm comm);
    /** An InputError when the checkpoint's state has not @p n_dofs DoFs (or another number
     *  of ranks wrote it). */
    void
    load(const Checkpoint  &c,
         const std::string &prefix,
         IntegrationState  &state,
         const FieldVector &layout);

    void
    save(Checkpoint &c, const std::string &prefix, const EnergyAccount &energy);
    void
    load(const Checkpoint &c, const std::string &prefix, EnergyAccount &energy);

    void
    save(Checkpoint &c, const std::string &prefix, const SystemForces &forces);
    void
    load(const Checkpoint  &c,
         const std::string &prefix,
         SystemForces      &forces,
         const FieldVector &layout);

    /** What every FE integrator keeps of its last accepted increment, under @p prefix (the
     *  state under "state/"): its forces, energy account and reactions. */
    void
    save_increment(Checkpoint             &c,
                   const std::string      &prefix,
                   const IntegrationState &state,
                   const SystemForces     &forces,
                   const EnergyAccount    &energy,
                   const FieldVector      &reactions);
    /** The inverse of save_increment(); @p layout gives the fields' distribution. */
    void
    load_increment(const Checkpoint  &c,
                   const std::string &prefix,
                   const FieldVector &layout,
                   IntegrationState  &state,
                   SystemForces      &forces,
                   EnergyAccount     &energy,
                   FieldVector       &reactions);
  } // namespace state_checkpoint
} // namespace flexmbd
