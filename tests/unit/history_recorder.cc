// HistoryRecorder and ModelHistory: the header, units line and rows of history.csv in the order
// the columns were registered; chord deflections and unwrapped joint angles of a known motion;
// a value that is not finite stops the run before its row, naming the column and the time.

#include <flexmbd/base/input_error.h>
#include <flexmbd/postprocessing/model_history.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "check.h"

using namespace flexmbd;

namespace
{
  /** A probe B turning on a circle of radius 400 about the origin, A fixed at the origin, and
   *  a probe M at the midpoint of AB moved sideways by 2 (a known chord deflection); one joint
   *  turning at the same rate; energies that make E_total = 1. */
  struct CircleSource : HistorySource
  {
    double t = 0.0;
    double
    time() const override
    {
      return t;
    }
    EnergyAccount
    energies() const override
    {
      EnergyAccount e;
      e.kinetic       = 3.0;
      e.external_work = 2.0;
      return e;
    }
    ProbeValue
    probe(const unsigned int i) const override
    {
      const double       theta = 2.0 * t; // rad
      const Tensor<1, 3> X({0.0, 400.0, 0.0});
      ProbeValue         p;
      if (i == 0)
        return p; // A at the origin, at rest
      const Tensor<1, 3> b({-400.0 * std::sin(theta), 400.0 * std::cos(theta), 0.0});
      if (i == 1)
        p.position = b;
      else // M: midpoint of AB, 2 to the left of the chord's direction
        p.position = 0.5 * b + 2.0 * Tensor<1, 3>({-std::cos(theta), -std::sin(theta), 0.0});
      p.displacement = p.position - (i == 1 ? X : 0.5 * X);
      return p;
    }
    double
    station_von_mises(const unsigned int) const override
    {
      return t > 2.5 ? std::numeric_limits<double>::quiet_NaN() : 10.0 * t;
    }
    JointValue
    joint(const unsigned int) const override
    {
      JointValue j;
      j.angle = std::remainder(2.0 * t, 2.0 * M_PI); // wraps at pi
      return j;
    }
    double
    driver_moment(const unsigned int) const override
    {
      return 0.0;
    }
  };

  std::vector<std::string>
  read_lines(const std::string &file)
  {
    std::ifstream            in(file);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);)
      lines.push_back(line);
    return lines;
  }
} // namespace

int
main()
{
  HistoryLayout layout;
  layout.probes   = {"A", "B", "M"};
  layout.chords   = {{}, {}, {0, 1}};
  layout.stations = {"S"};
  layout.joints   = {"J"};
  CircleSource source;
  ModelHistory history(layout, source);
  history.open("history_recorder_test.csv", {"test"});

  // Rows up to t = 2.5 s: the joint turns through 5 rad, past pi, so the unwrapped angle must
  // keep growing; the step 0.5 s turns it by 1 rad (less than pi) per row.
  double worst_angle = 0.0, worst_chord = 0.0;
  for (int k = 0; k <= 5; ++k)
    {
      source.t = 0.5 * k;
      history.write_row();
    }
  bool        stopped = false;
  std::string message;
  source.t = 3.0;
  try
    {
      history.write_row();
    }
  catch (const SolverError &e)
    {
      stopped = true;
      message = e.what();
    }
  test::check_below("a NaN station value stops the run (1 if not)", stopped ? 0.0 : 1.0, 0.0);
  test::check_below("the message names the column and the time (1 if not)",
                    message.find("S_vm") != std::string::npos &&
                            message.find("time = 3") != std::string::npos
                        ? 0.0
                        : 1.0,
                    0.0);

  const auto  lines  = read_lines("history_recorder_test.csv");
  std::size_t header = 0;
  while (header < lines.size() && lines[header][0] == '#')
    ++header;
  test::check_below(
      "a '# column units:' line above the header (1 if not)",
      lines[header - 1].find("# column units: time [time], W_ext [energy]") == 0 ? 0.0 : 1.0,
      0.0);
  const std::string expected_header =
      "time,W_ext,E_kin,E_int,E_joint,E_visc,E_damp,E_total,A_ux,A_uy,A_uz,A_vx,A_vy,A_vz,B_ux,"
      "B_uy,B_uz,B_vx,B_vy,B_vz,M_ux,M_uy,M_uz,M_vx,M_vy,M_vz,M_defl,S_vm,J_angle,J_gap,J_tilt,"
      "J_Fx,J_Fy,J_Fz,J_Mtilt";
  test::check_below("header in the registered order (1 if not)",
                    lines[header] == expected_header ? 0.0 : 1.0,
                    0.0);
  test::check_close("rows written: 6 (the NaN row is not)", lines.size() - header - 1, 6, 0);
  for (std::size_t r = header + 1; r < lines.size(); ++r)
    {
      std::vector<double> v;
      std::stringstream   s(lines[r]);
      for (std::string cell; std::getline(s, cell, ',');)
        v.push_back(std::stod(cell));
      test::check_close(
          "row " + std::to_string(r - header) + " complete: columns", v.size(), 35, 0);
      worst_angle = std::max(worst_angle, std::abs(v[28] - 2.0 * v[0]));
      worst_chord = std::max(worst_chord, std::abs(v[26] - 2.0));
      test::check_close("E_total = E_kin - W_ext", v[7], 1.0, 1e-15);
    }
  test::check_below("unwrapped joint angle = 2 t past +-pi: max error (rad)", worst_angle, 1e-9);
  test::check_below("chord deflection of M = 2: max error", worst_chord, 1e-9);
  return test::failures == 0 ? 0 : 1;
}
