#pragma once

#include <deal.II/lac/vector.h>

#include <algorithm>

namespace flexmbd
{
  /**
   * The modal coordinates eta at which a kept (cached) result of a body was computed. The
   * result holds for another eta only if it is the same, bit for bit, so keeping a result can
   * never change one: a body's mass matrix, forces and faces ask for the same eta-dependent
   * quantities several times per evaluation, and an iteration matrix's differences move one
   * body at a time.
   */
  class KeptCoordinates
  {
  public:
    /** Whether the kept result holds at @p eta. If it does not, @p eta becomes the kept
     *  coordinates: the caller then computes the result anew. */
    bool
    holds(const dealii::Vector<double> &eta)
    {
      if (valid && kept.size() == eta.size() && std::equal(kept.begin(), kept.end(), eta.begin()))
        return true;
      kept  = eta;
      valid = true;
      return false;
    }
    /** Drop the kept result (what it was computed from has changed). */
    void
    forget()
    {
      valid = false;
    }

  private:
    dealii::Vector<double> kept;
    bool                   valid = false;
  };
} // namespace flexmbd
