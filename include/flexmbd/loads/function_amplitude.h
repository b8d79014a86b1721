#pragma once

#include <deal.II/base/function_parser.h>

#include <flexmbd/loads/amplitude.h>

#include <map>
#include <string>

namespace flexmbd
{
  /**
   * A(t) given as a formula of t (muparser syntax through dealii::FunctionParser<1>), e.g. a
   * haversine pulse 0.5*(1-cos(2*pi*t/T)) or a linear sine sweep sin(2*pi*(f0 + 0.5*k*t)*t):
   * the shapes that a table would only approximate. pi and E (Euler's number) are known, and
   * further named constants may be given.
   */
  class FunctionAmplitude : public Amplitude
  {
  public:
    /**
     * Parse @p expression. A syntax error, an unknown name or a value at t = 0 that is not a
     * finite number is an InputError that quotes the expression (the caller adds the entry).
     */
    FunctionAmplitude(const std::string                   &expression,
                      const std::map<std::string, double> &constants);
    double
    value(double t) const override;

  private:
    dealii::FunctionParser<1> function;
  };
} // namespace flexmbd
