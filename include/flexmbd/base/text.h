#pragma once

#include <deal.II/base/tensor.h>

#include <map>
#include <string>
#include <vector>

namespace flexmbd::text
{
  /** Split @p s at every @p separator and trim each piece; empty pieces are dropped. */
  std::vector<std::string>
  split(const std::string &s, char separator = ',');

  /** The @p pieces with @p separator between them. */
  std::string
  join(const std::vector<std::string> &pieces, const std::string &separator = ",");

  /** @p s without leading and trailing white space. */
  std::string
  trim(const std::string &s);

  /**
   * Parse "x, y, z" into a vector; @p what names the entry for the error message
   * (e.g. "Probe B/Point").
   */
  dealii::Tensor<1, 3>
  parse_point(const std::string &s, const std::string &what);

  /**
   * Parse a finite number, with @p what naming the entry in the error message: "nan", "inf"
   * and overflowing values are refused, as they would only surface later as a NaN in a solve.
   */
  double
  parse_double(const std::string &s, const std::string &what);

  /**
   * Parse comma-separated "name=value" pairs ("L=400, a=10") into a map; @p what names the
   * entry in the error message.
   */
  std::map<std::string, double>
  parse_assignments(const std::string &s, const std::string &what);
} // namespace flexmbd::text
