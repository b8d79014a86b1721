#include <flexmbd/base/input_error.h>
#include <flexmbd/multibody/ida_memory_checkpoint.h>

#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

// IDA's own memory (installed with SUNDIALS): the step history, which the public interface
// neither reads nor sets. No other file includes it.
#include <ida/ida_impl.h>

namespace flexmbd
{
  namespace ida_memory_checkpoint
  {
    namespace
    {
      /** IDA's vectors a checkpoint holds: the divided differences phi_j (as many as were
       *  allocated for the maximum order), the weights and the last step's work vectors. */
      std::vector<std::pair<std::string, N_Vector>>
      history_vectors(IDAMemRec *m)
      {
        std::vector<std::pair<std::string, N_Vector>> v;
        for (int j = 0; j <= m->ida_maxord_alloc; ++j)
          v.emplace_back("phi/" + std::to_string(j), m->ida_phi[j]);
        v.insert(v.end(),
                 {{"ewt", m->ida_ewt},
                  {"ee", m->ida_ee},
                  {"yy", m->ida_yy},
                  {"yp", m->ida_yp},
                  {"delta", m->ida_delta},
                  {"savres", m->ida_savres}});
        return v;
      }

      /** IDA's coefficient arrays of the variable-step BDF. */
      std::vector<std::pair<std::string, realtype *>>
      history_arrays(IDAMemRec *m)
      {
        return {{"psi", m->ida_psi},
                {"alpha", m->ida_alpha},
                {"beta", m->ida_beta},
                {"sigma", m->ida_sigma},
                {"gamma", m->ida_gamma}};
      }

      /** IDA's step sizes, times and Newton coefficients, in the order of "bdf/scalars". */
      std::vector<realtype *>
      history_scalars(IDAMemRec *m)
      {
        return {&m->ida_hin,
                &m->ida_h0u,
                &m->ida_hh,
                &m->ida_hused,
                &m->ida_eta,
                &m->ida_tn,
                &m->ida_tretlast,
                &m->ida_cj,
                &m->ida_cjlast,
                &m->ida_cjold,
                &m->ida_cjratio,
                &m->ida_ss,
                &m->ida_oldnrm,
                &m->ida_epsNewt,
                &m->ida_toldel,
                &m->ida_tolsf,
                &m->ida_tstop};
      }

      /** IDA's orders, phase and counters, in the order of "bdf/integers" (which ends with
       *  the allocated maximum order, checked on loading, not set). */
      std::vector<std::variant<int *, long int *>>
      history_integers(IDAMemRec *m)
      {
        return {&m->ida_kk,
                &m->ida_kused,
                &m->ida_knew,
                &m->ida_phase,
                &m->ida_ns,
                &m->ida_nst,
                &m->ida_nre,
                &m->ida_ncfn,
                &m->ida_netf,
                &m->ida_nni,
                &m->ida_nnf,
                &m->ida_nsetups,
                &m->ida_tstopset};
      }
    } // namespace

    void
    save(void *ida_memory, const unsigned int size, Checkpoint &c)
    {
      auto *m = static_cast<IDAMemRec *>(ida_memory);
      for (const auto &[name, x] : history_vectors(m))
        {
          const double *d = N_VGetArrayPointer(x);
          c.put("bdf/" + name, std::vector<double>(d, d + size));
        }
      for (const auto &[name, values] : history_arrays(m))
        c.put("bdf/" + name, std::vector<double>(values, values + MXORDP1));
      std::vector<double> scalars, integers;
      for (const realtype *x : history_scalars(m))
        scalars.push_back(*x);
      for (const auto &x : history_integers(m))
        integers.push_back(std::visit([](const auto *i) { return double(*i); }, x));
      integers.push_back(double(m->ida_maxord_alloc));
      c.put("bdf/scalars", scalars);
      c.put("bdf/integers", integers);
    }

    void
    load(const Checkpoint &c, const unsigned int size, void *ida_memory)
    {
      auto             *m        = static_cast<IDAMemRec *>(ida_memory);
      const auto        integers = history_integers(m);
      const auto       &ints     = c.get("bdf/integers");
      const std::size_t n_ints   = integers.size() + 1;
      check_input(ints.size() == n_ints && int(ints[n_ints - 1]) == m->ida_maxord_alloc &&
                      c.get("bdf/ewt").size() == size,
                  "the checkpoint " + c.file() +
                      " holds another BDF (maximum order or size of the state differs)");
      for (const auto &[name, x] : history_vectors(m))
        {
          const auto &d = c.get("bdf/" + name);
          std::copy(d.begin(), d.end(), N_VGetArrayPointer(x));
        }
      for (const auto &[name, values] : history_arrays(m))
        {
          const auto &d = c.get("bdf/" + name);
          std::copy(d.begin(), d.end(), values);
        }
      const auto &s       = c.get("bdf/scalars");
      const auto  scalars = history_scalars(m);
      for (unsigned int i = 0; i < scalars.size(); ++i)
        *scalars[i] = s.at(i);
      for (unsigned int i = 0; i < integers.size(); ++i)
        std::visit([&](auto *x) { *x = std::remove_pointer_t<decltype(x)>(ints[i]); }, integers[i]);
    }
  } // namespace ida_memory_checkpoint
} // namespace flexmbd
