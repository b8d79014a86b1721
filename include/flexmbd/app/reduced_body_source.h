#pragma once

#include <flexmbd/app/finite_element_model.h>
#include <flexmbd/app/parameters/body_parameters.h>
#include <flexmbd/app/parameters/reduction_parameters.h>
#include <flexmbd/joints/attachment.h>
#include <flexmbd/rom/reduced_model.h>

#include <memory>
#include <string>
#include <vector>

namespace flexmbd
{
  /** A face a reduced body is attached by (a joint's or a moment's), with the entry that
   *  first named it. */
  struct InterfaceUse
  {
    std::string                 face;
    std::shared_ptr<Attachment> attachment;
    std::string                 context;
  };

  /**
   * Where a reduced body's Craig–Bampton model comes from, for the Multibody analysis' reduced
   * bodies and the Transient analysis' substructures alike: its Reduced model file, read and
   * checked against the mesh, the material and the faces it is attached by; or the body
   * reduced from @p model now, with those faces as its interfaces. An InputError names the
   * .prm @p file and the entry.
   */
  namespace reduced_body_source
  {
    /** The body's file (Body NAME/Reduced model file), read and checked. */
    std::unique_ptr<ReducedModel>
    read(const std::string               &file,
         const BodyParameters            &body,
         const FiniteElementModel        &model,
         const std::vector<InterfaceUse> &uses);

    /** The body reduced now (Body NAME/Number of normal modes, subsection Reduction). */
    std::unique_ptr<ReducedModel>
    reduce(const std::string               &file,
           const BodyParameters            &body,
           FiniteElementModel              &model,
           const std::vector<InterfaceUse> &uses,
           const ReductionParameters       &reduction);
  } // namespace reduced_body_source
} // namespace flexmbd
