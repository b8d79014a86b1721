#pragma once

#include <flexmbd/app/restart.h>

#include <ostream>

namespace flexmbd
{
  /**
   * One kind of analysis of a model (transient FE, frequency, reduction, multibody), chosen by
   * the .prm's top-level `Analysis` entry and registered in analysis_registry.cc. Its
   * constructor parses and checks every entry it uses and builds what it needs — everything
   * that can be found wrong without solving — so `--dry-run` (construct, print_summary) reports
   * the same input errors as run(). A new analysis is a new class plus one registration line.
   */
  class Analysis
  {
  public:
    virtual ~Analysis() = default;

    /** What was built (mesh, DoFs, bodies, joints, integrator settings). */
    virtual void
    print_summary(std::ostream &out) const = 0;

    /** Solve, writing the outputs to the output directory; with options.restart, continue
     *  from the newest checkpoint there (a transient analysis; the others refuse). */
    virtual void
    run(const RunOptions &options) = 0;
  };
} // namespace flexmbd
