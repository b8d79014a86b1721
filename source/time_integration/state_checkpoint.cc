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
      c.put(prefix + "u", state.u);
      c.put(prefix + "v", state.v);
      c.put(prefix + "a", state.a);
    }

    void
    load(const Checkpoint  &c,
         const std::string &prefix,
         IntegrationState  &state,
         const unsigned int n_dofs)
    {
      state.time = c.number(prefix + "time");
      c.get(prefix + "u", state.u);
      check_input(state.u.size() == n_dofs,
                  "the checkpoint " + c.file() + " has " + std::to_string(state.u.size()) +
                      " DoFs, the model " + std::to_string(n_dofs));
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
    load(const Checkpoint &c, const std::string &prefix, SystemForces &f)
    {
      c.get(prefix + "internal", f.internal);
      c.get(prefix + "damping", f.damping);
      c.get(prefix + "external", f.external);
      c.get(prefix + "bulk_viscosity", f.bulk_viscosity);
      const auto &e = c.get(prefix + "stored_energies");
      check_input(e.size() == 2,
                  "the checkpoint " + c.file() + ": bad " + prefix + "stored_energies");
      f.strain_energy = e[0];
      f.joint_energy  = e[1];
    }
  } // namespace state_checkpoint
} // namespace flexmbd
