#pragma once

#include <flexmbd/multibody/body_pose.h>

#include <vector>

namespace flexmbd
{
  /** The multibody model at one time: poses, velocities, accelerations, multipliers, and the
   *  time integrals of the loads' and the modal damping's power. */
  struct MultibodyState
  {
    double                time = 0.0;
    std::vector<BodyPose> q;
    Vector<double>        v, a, lambda;
    double                external_work = 0.0, damping_dissipation = 0.0;
  };
} // namespace flexmbd
