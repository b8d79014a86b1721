#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace flexmbd
{
  /**
   * A time function A(t) that scales a load or a prescribed motion (Abaqus' *AMPLITUDE).
   * Dimensionless: the load's vector or value carries the unit.
   */
  class Amplitude
  {
  public:
    virtual ~Amplitude() = default;
    virtual double
    value(double t) const = 0;
  };

  /** A(t) = c. */
  class ConstantAmplitude : public Amplitude
  {
  public:
    explicit ConstantAmplitude(double c)
        : c(c)
    {
    }
    double
    value(double) const override
    {
      return c;
    }

  private:
    double c;
  };

  /**
   * A ramp from v0 at t0 to v1 at t1 along a step polynomial of x = (t - t0)/(t1 - t0),
   * constant outside: Abaqus' smooth step 10x^3 - 15x^4 + 6x^5 (zero first and second
   * derivatives at both ends), or the cubic step 3x^2 - 2x^3 (zero first derivatives).
   */
  class RampAmplitude : public Amplitude
  {
  public:
    enum class Shape
    {
      smooth_step,
      cubic_step
    };
    RampAmplitude(Shape shape, double t0, double t1, double v0, double v1);
    double
    value(double t) const override;

  private:
    Shape  shape;
    double t0, t1, v0, v1;
  };

  /** Piecewise linear through (t_k, A_k), constant beyond the ends (Abaqus' tabular). */
  class TableAmplitude : public Amplitude
  {
  public:
    /**
     * Read "time, value" rows from a CSV file; lines starting with '#' and a non-numeric
     * header row are skipped. Times must increase. Errors name the file and line.
     */
    static std::unique_ptr<TableAmplitude>
    from_csv(const std::string &file, const std::string &context);

    explicit TableAmplitude(std::vector<std::pair<double, double>> points);
    double
    value(double t) const override;

  private:
    std::vector<std::pair<double, double>> points;
  };

  /** A linear combination sum_k c_k A_k(t) of other amplitudes. */
  class SumAmplitude : public Amplitude
  {
  public:
    void
    add_term(double coefficient, std::shared_ptr<const Amplitude> amplitude);
    double
    value(double t) const override;

  private:
    std::vector<std::pair<double, std::shared_ptr<const Amplitude>>> terms;
  };
} // namespace flexmbd
