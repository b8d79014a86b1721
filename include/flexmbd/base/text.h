#pragma once

#include <deal.II/base/tensor.h>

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

  /** Parse a number, with @p what naming the entry in the error message. */
  double
  parse_double(const std::string &s, const std::string &what);
} // namespace flexmbd::text
