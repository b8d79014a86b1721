#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>
#include <flexmbd/loads/amplitude.h>

#include <algorithm>
#include <fstream>

namespace flexmbd
{
  RampAmplitude::RampAmplitude(const Shape  shape,
                               const double t0,
                               const double t1,
                               const double v0,
                               const double v1)
      : shape(shape)
      , t0(t0)
      , t1(t1)
      , v0(v0)
      , v1(v1)
  {
    check_input(t1 > t0,
                "amplitude ramp: End time must be greater than Start time (got " +
                    std::to_string(t0) + " and " + std::to_string(t1) + ")");
  }

  double
  RampAmplitude::value(const double t) const
  {
    const double x = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
    const double s = (shape == Shape::smooth_step) ? x * x * x * (10.0 - 15.0 * x + 6.0 * x * x)
                                                   : x * x * (3.0 - 2.0 * x);
    return v0 + (v1 - v0) * s;
  }

  TableAmplitude::TableAmplitude(std::vector<std::pair<double, double>> points)
      : points(std::move(points))
  {
  }

  std::unique_ptr<TableAmplitude>
  TableAmplitude::from_csv(const std::string &file, const std::string &context)
  {
    std::ifstream in(file);
    check_input(static_cast<bool>(in), context + ": cannot open table file '" + file + "'");
    std::vector<std::pair<double, double>> points;
    std::string                            line;
    unsigned int                           line_number = 0;
    while (std::getline(in, line))
      {
        ++line_number;
        const std::string t = text::trim(line);
        if (t.empty() || t[0] == '#')
          continue;
        const auto        pieces = text::split(t, ',');
        const std::string where =
            context + ": table file '" + file + "', line " + std::to_string(line_number);
        check_input(pieces.size() == 2, where + ": expected 'time, value', got '" + line + "'");
        // A first row of column names is allowed.
        if (points.empty() && !(std::isdigit(pieces[0][0]) || pieces[0][0] == '-' ||
                                pieces[0][0] == '.' || pieces[0][0] == '+'))
          continue;
        const double time  = text::parse_double(pieces[0], where);
        const double value = text::parse_double(pieces[1], where);
        check_input(points.empty() || time > points.back().first, where + ": times must increase");
        points.emplace_back(time, value);
      }
    check_input(!points.empty(), context + ": table file '" + file + "' has no rows");
    return std::make_unique<TableAmplitude>(std::move(points));
  }

  double
  TableAmplitude::value(const double t) const
  {
    if (t <= points.front().first)
      return points.front().second;
    if (t >= points.back().first)
      return points.back().second;
    const auto upper =
        std::upper_bound(points.begin(), points.end(), t, [](const double time, const auto &p) {
          return time < p.first;
        });
    const auto   lower = upper - 1;
    const double w     = (t - lower->first) / (upper->first - lower->first);
    return (1.0 - w) * lower->second + w * upper->second;
  }

  void
  SumAmplitude::add_term(const double coefficient, std::shared_ptr<const Amplitude> amplitude)
  {
    terms.emplace_back(coefficient, std::move(amplitude));
  }

  double
  SumAmplitude::value(const double t) const
  {
    double sum = 0.0;
    for (const auto &[c, a] : terms)
      sum += c * a->value(t);
    return sum;
  }
} // namespace flexmbd
