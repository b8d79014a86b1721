// RotatingFrame and the NAME_frame_u* columns of ModelHistory: a probe that turns rigidly with
// the prescribed angle about a skew axis through an offset centre has zero displacement in the
// frame, to round-off, at angles far beyond 2 pi; a deflection added in the rotating frame is
// recovered exactly; a probe without a frame gets no columns.

#include <flexmbd/base/input_error.h>
#include <flexmbd/postprocessing/model_history.h>
#include <flexmbd/postprocessing/rotating_frame.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "check.h"
#include "history_source_stub.h"

using namespace flexmbd;

namespace
{
  const Tensor<1, 3> centre({120.0, -35.0, 8.0});
  const Tensor<1, 3> axis({1.0, 2.0, 2.0}); // |axis| = 3: the frame normalizes it

  /** The prescribed angle: a spin-up-like parabola, far past 2 pi at the test times. */
  double
  prescribed_angle(const double t)
  {
    return 0.5 * t * t + 0.3 * t;
  }

  /** R(phi) v by the matrix form I + sin(phi) K + (1 - cos(phi)) K^2, K = [e]_x: an
   *  independent formula from the frame's vector form of Rodrigues' rotation. */
  Tensor<1, 3>
  rotate(const Tensor<1, 3> &v, const double phi)
  {
    const Tensor<1, 3> e = axis / axis.norm();
    Tensor<2, 3>       K;
    K[0][1]        = -e[2];
    K[0][2]        = e[1];
    K[1][0]        = e[2];
    K[1][2]        = -e[0];
    K[2][0]        = -e[1];
    K[2][1]        = e[0];
    Tensor<2, 3> R = dealii::unit_symmetric_tensor<3>();
    R += std::sin(phi) * K + (1.0 - std::cos(phi)) * K * K;
    return R * v;
  }

  /** Known deflection in the frame at time t (length). */
  Tensor<1, 3>
  deflection(const double t)
  {
    return Tensor<1, 3>({3.0 * std::sin(t), -40.0 + 2.0 * t, 0.5 * std::cos(3.0 * t)});
  }

  const Tensor<1, 3> X_rigid({520.0, 10.0, -4.0}), X_deflected({300.0, -60.0, 25.0});

  /** Probe 0 turns rigidly with the frame, probe 1 turns with it plus deflection(t) in the
   *  frame, probe 2 (no frame) stands still. */
  struct SpinningSource : test::HistorySourceStub
  {
    ProbeValue
    probe(const unsigned int i) const override
    {
      ProbeValue p;
      if (i == 2)
        return p;
      const Tensor<1, 3> X = (i == 0 ? X_rigid : X_deflected);
      const Tensor<1, 3> d = (i == 0 ? Tensor<1, 3>() : deflection(t));
      p.position           = centre + rotate(X - centre + d, prescribed_angle(t));
      p.displacement       = p.position - X;
      return p;
    }
  };
} // namespace

int
main()
{
  const RotatingFrame frame(centre, axis, prescribed_angle);

  // The frame alone: rigid rotation -> 0, deflection recovered, at angles up to ~5000 rad.
  double worst_rigid = 0.0, worst_deflection = 0.0;
  for (const double t : {0.0, 0.7, 2.5, 3.9, 11.0, 37.0, 100.0})
    {
      const double       phi = prescribed_angle(t);
      const Tensor<1, 3> x   = centre + rotate(X_rigid - centre, phi);
      worst_rigid            = std::max(worst_rigid, frame.displacement(x, X_rigid, t).norm());
      const Tensor<1, 3> y   = centre + rotate(X_deflected - centre + deflection(t), phi);
      worst_deflection       = std::max(worst_deflection,
                                  (frame.displacement(y, X_deflected, t) - deflection(t)).norm());
    }
  // Round-off of cos/sin at an angle phi is ~ phi eps, times the radius (~400).
  test::check_below("rigid rotation: |u_frame| up to phi = 5030 rad (length)", worst_rigid, 1e-9);
  test::check_below("deflection in the frame recovered (length)", worst_deflection, 1e-9);
  test::check_close("angle() is theta_p(t)", frame.angle(3.0), prescribed_angle(3.0), 1e-15);

  // Through ModelHistory: the columns, their order, their values.
  HistoryLayout layout;
  layout.probes = {"RIGID", "BENT", "STILL"};
  layout.chords = {{}, {}, {}};
  layout.frames = {frame, frame}; // STILL: none (frames may be shorter than probes)
  SpinningSource source;
  ModelHistory   history(layout, source);
  history.open("rotating_frame_test.csv", {"test"});
  const std::vector<double> times = {0.0, 1.0, 4.0, 9.0, 25.0};
  for (const double t : times)
    {
      source.t = t;
      history.write_row();
    }

  std::ifstream            in("rotating_frame_test.csv");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#')
      lines.push_back(line);
  const std::string header = lines.at(0);
  test::check_below(
      "frame columns after the probes' u and v, none for STILL (1 if not)",
      header.find("STILL_vz,RIGID_frame_ux,RIGID_frame_uy,RIGID_frame_uz,BENT_frame_ux,"
                  "BENT_frame_uy,BENT_frame_uz") != std::string::npos &&
              header.find("STILL_frame") == std::string::npos
          ? 0.0
          : 1.0,
      0.0);
  std::vector<std::string> names;
  {
    std::stringstream s(header);
    for (std::string n; std::getline(s, n, ',');)
      names.push_back(n);
  }
  const auto column = [&](const std::string &name) {
    for (unsigned int c = 0; c < names.size(); ++c)
      if (names[c] == name)
        return c;
    return 0u;
  };
  double worst_row_rigid = 0.0, worst_row_bent = 0.0;
  for (unsigned int r = 0; r < times.size(); ++r)
    {
      std::vector<double> v;
      std::stringstream   s(lines.at(r + 1));
      for (std::string n; std::getline(s, n, ',');)
        v.push_back(std::stod(n));
      const Tensor<1, 3> d = deflection(times[r]);
      for (unsigned int k = 0; k < 3; ++k)
        {
          const std::string q = std::string("_frame_u") + "xyz"[k];
          worst_row_rigid     = std::max(worst_row_rigid, std::abs(v[column("RIGID" + q)]));
          worst_row_bent      = std::max(worst_row_bent, std::abs(v[column("BENT" + q)] - d[k]));
        }
    }
  // history.csv keeps ~10 significant digits.
  test::check_below("RIGID_frame_u* = 0 in history.csv (length)", worst_row_rigid, 1e-6);
  test::check_below("BENT_frame_u* = the deflection in history.csv (length)", worst_row_bent, 1e-6);
  return test::result();
}
