#pragma once

#include <deal.II/base/parameter_handler.h>

#include <flexmbd/app/model_input.h>

#include <string>

namespace flexmbd
{
  /**
   * Subsection Time integration: the scheme, the time axis and the automatic increments.
   * Declared with its patterns, read once and checked (doc/parameters.md).
   */
  struct TimeIntegrationParameters
  {
    /** Time integration/Scheme. */
    enum class Scheme
    {
      hht,
      newmark,
      static_loading,
      central_difference,
      bdf
    };
    /** The entry's spelling of @p scheme ("Central difference"). */
    static std::string
    name(Scheme scheme);

    Scheme scheme               = Scheme::hht;
    double end_time             = 1.0;  ///< s
    double time_step_size       = 1e-3; ///< s, the (initial) increment
    double hht_alpha            = -0.05;
    double spectral_radius      = -1.0; ///< in [0.5, 1]: sets alpha; otherwise unused
    double newmark_beta         = 0.25;
    double newmark_gamma        = 0.5;
    bool   automatic_increments = false;
    double minimum_increment    = 1e-9; ///< s
    double maximum_increment    = 1e-2; ///< s
    double error_tolerance      = 1e-3; ///< on the local displacement error (length)

    /** HHT's alpha: from the spectral radius when that is in [0.5, 1], else HHT alpha. */
    double
    effective_alpha() const;

    static void
    declare(dealii::ParameterHandler &prm);

    /** Read and check the entries; an InputError names the file and the entry. */
    void
    parse(const ModelInput &input);
  };
} // namespace flexmbd
