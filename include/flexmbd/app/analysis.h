#pragma once

#include <flexmbd/app/run_options.h>

#include <ostream>

namespace flexmbd
{
  class FiniteElementModel;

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

    /** What was built (mesh, DoFs, bodies, joints): the summary of the FE model the analysis
     *  is of (the multibody model's too: it is made from one). */
    void
    print_summary(std::ostream &out) const;

    /** Solve, writing the outputs to the output directory; with options.restart, continue
     *  from the newest checkpoint there (a transient analysis; the others refuse). */
    virtual void
    run(const RunOptions &options) = 0;

  protected:
    /** The mesh, bodies and components the analysis is of. */
    virtual const FiniteElementModel &
    finite_element_model() const = 0;
  };
} // namespace flexmbd
