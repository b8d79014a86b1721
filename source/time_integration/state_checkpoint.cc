#include <flexmbd/base/input_error.h>
#include <flexmbd/time_integration/state_checkpoint.h>

namespace flexmbd
{
  namespace state_checkpoint
  {
    void
    save(Checkpoint &c, const std::string &prefix, const IntegrationState &state)
    {
      c.put(prefix + "time", state.time);
      // The DoF numbering depends on the partition: a restart needs the same number of ranks.
      c.put(prefix + "ranks",
            static_cast<double>(
                dealii::Utilities::MPI::n_mpi_processes(state.u.get_mpi_communicator())));
      c.put(prefix + "u", state.u);
      c.put(prefix + "v", state.v);
      c.put(prefix + "a", state.a);
    }

    void
    check_ranks(const Checkpoint &c, const std::string &prefix, const MPI_Comm comm)
    {
      const unsigned int ranks   = dealii::Utilities::MPI::n_mpi_processes(comm);
      const unsigned int written = c.has(prefix + "ranks") ? c.number(prefix + "ranks") : 1;
      check_input(written == ranks,
                  "the checkpoint " + c.file() + " was written by a run on " +
                      std::to_string(written) + " MPI ranks; restart it on as many (this run has " +
                      std::to_string(ranks) + ")");
    }

    void
    load(const Checkpoint  &c,
         const std::string &prefix,
         IntegrationState  &state,
         const FieldVector &layout)
    {
      state.time = c.number(prefix + "time");
      check_ranks(c, prefix, layout.get_mpi_communicator());
      const auto &u = c.get(prefix + "u");
      check_input(u.size() == layout.size(),
                  "the checkpoint " + c.file() + " has " + std::to_string(u.size()) +
                      " DoFs, the model " + std::to_string(layout.size()));
      for (FieldVector *w : {&state.u, &state.v, &state.a})
        w->reinit(layout);
      c.get(prefix + "u", state.u);
      c.get(prefix + "v", state.v);
      c.get(prefix + "a", state.a);
    }

    void
    save(Checkpoint &c, const std::string &prefix, const EnergyAccount &e)
    {
      c.put(prefix + "energies",
            std::vector<double>{e.external_work,
                                e.kinetic,
                                e.internal,
                                e.joint,
                                e.viscous_dissipation,
                                e.damping_dissipation});
    }

    void
    load(const Checkpoint &c, const std::string &prefix, EnergyAccount &e)
    {
      const auto &v = c.get(prefix + "energies");
      check_input(v.size() == 6, "the checkpoint " + c.file() + ": bad " + prefix + "energies");
      e.external_work       = v[0];
      e.kinetic             = v[1];
      e.internal            = v[2];
      e.joint               = v[3];
      e.viscous_dissipation = v[4];
      e.damping_dissipation = v[5];
    }

    void
    save(Checkpoint &c, const std::string &prefix, const SystemForces &f)
    {
      c.put(prefix + "internal", f.internal);
      c.put(prefix + "damping", f.damping);
      c.put(prefix + "external", f.external);
      c.put(prefix + "bulk_viscosity", f.bulk_viscosity);
      c.put(prefix + "stored_energies", std::vector<double>{f.strain_energy, f.joint_energy});
    }

    void
    load(const Checkpoint &c, const std::string &prefix, SystemForces &f, const FieldVector &layout)
    {
      f.reinit(layout);
      f.bulk_viscosity.reinit(layout);
      c.get(prefix + "internal", f.internal);
      c.get(prefix + "damping", f.damping);
      c.get(prefix + "external", f.external);
      if (c.get(prefix + "bulk_viscosity").empty())
        f.bulk_viscosity.reinit(0);
      else
        c.get(prefix + "bulk_viscosity", f.bulk_viscosity);
      const auto &e = c.get(prefix + "stored_energies");
      check_input(e.size() == 2,
                  "the checkpoint " + c.file() + ": bad " + prefix + "stored_energies");
      f.strain_energy = e[0];
      f.joint_energy  = e[1];
    }

    void
    save_increment(Checkpoint             &c,
                   const std::string      &prefix,
                   const IntegrationState &state,
                   const SystemForces     &forces,
                   const EnergyAccount    &energy,
                   const FieldVector      &reactions)
    {
      save(c, "state/", state);
      save(c, prefix + "forces/", forces);
      save(c, prefix, energy);
      c.put(prefix + "reactions", reactions);
    }

    void
    load_increment(const Checkpoint  &c,
                   const std::string &prefix,
                   const FieldVector &layout,
                   IntegrationState  &state,
                   SystemForces      &forces,
                   EnergyAccount     &energy,
                   FieldVector       &reactions)
    {
      load(c, "state/", state, layout);
      load(c, prefix + "forces/", forces, layout);
      reactions.reinit(layout);
      load(c, prefix, energy);
      c.get(prefix + "reactions", reactions);
    }
  } // namespace state_checkpoint
} // namespace flexmbd
