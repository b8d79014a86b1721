#pragma once

#include <flexmbd/app/finite_element_model.h>
#include <flexmbd/app/parameters/reduction_parameters.h>
#include <flexmbd/joints/attachment.h>
#include <flexmbd/rom/craig_bampton.h>
#include <flexmbd/rom/reduced_model.h>

#include <memory>
#include <string>
#include <vector>

namespace flexmbd
{
  /**
   * A body of the FE model reduced by Craig–Bampton, free, at its reference state (other
   * bodies, prescribed DoFs and the joints left out: in the multibody model joints act on the
   * interface coordinates), with its modal damping (Reduction/Modal damping) and the stress
   * shapes of its basis at the stations on it: what the Reduction and the Multibody analyses
   * write to and read from a reduced-model file.
   */
  struct BodyReduction
  {
    ReducedModel                  model;
    std::unique_ptr<CraigBampton> rom;

    /** @p modes_entry names the entry of @p n_normal_modes for messages; @p settings gives
     *  the eigen shift and the modal damping. */
    BodyReduction(FiniteElementModel                             &fe_model,
                  const std::string                              &body,
                  const std::vector<std::shared_ptr<Attachment>> &interfaces,
                  unsigned int                                    n_normal_modes,
                  const std::string                              &modes_entry,
                  const ReductionParameters                      &settings);
  };
} // namespace flexmbd
