#include <flexmbd/base/input_error.h>
#include <flexmbd/multibody/multibody_checkpoint.h>

namespace flexmbd
{
  namespace multibody_checkpoint
  {
    void
    save(Checkpoint &c, const std::string &prefix, const MultibodyState &s)
    {
      std::vector<double> poses;
      for (const auto &pose : s.q)
        {
          for (unsigned int i = 0; i < 3; ++i)
            poses.push_back(pose.R[i]);
          for (unsigned int i = 0; i < 9; ++i)
            poses.push_back(pose.A[i / 3][i % 3]);
          poses.insert(poses.end(), pose.eta.begin(), pose.eta.end());
        }
      c.put(prefix + "time", s.time);
      c.put(prefix + "poses", poses);
      c.put(prefix + "v", s.v);
      c.put(prefix + "a", s.a);
      c.put(prefix + "lambda", s.lambda);
      c.put(prefix + "work", std::vector<double>{s.external_work, s.damping_dissipation});
    }

    void
    load(const Checkpoint &c, const std::string &prefix, MultibodyState &s)
    {
      const auto &poses = c.get(prefix + "poses");
      std::size_t size  = 0;
      for (const auto &pose : s.q)
        size += 12 + pose.eta.size();
      check_input(poses.size() == size,
                  "the checkpoint " + c.file() + " holds " + std::to_string(poses.size()) +
                      " pose coordinates, the model " + std::to_string(size) +
                      " (other bodies or other numbers of modes)");
      std::size_t o = 0;
      for (auto &pose : s.q)
        {
          for (unsigned int i = 0; i < 3; ++i)
            pose.R[i] = poses[o++];
          for (unsigned int i = 0; i < 9; ++i)
            pose.A[i / 3][i % 3] = poses[o++];
          for (unsigned int k = 0; k < pose.eta.size(); ++k)
            pose.eta[k] = poses[o++];
        }
      s.time = c.number(prefix + "time");
      c.get(prefix + "v", s.v);
      c.get(prefix + "a", s.a);
      c.get(prefix + "lambda", s.lambda);
      const auto &w         = c.get(prefix + "work");
      s.external_work       = w.at(0);
      s.damping_dissipation = w.at(1);
    }
  } // namespace multibody_checkpoint
} // namespace flexmbd
