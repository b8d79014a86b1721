#pragma once

#include <flexmbd/app/finite_element_model.h>
#include <flexmbd/app/model_input.h>
#include <flexmbd/app/reduced_body_source.h>
#include <flexmbd/rom/reduced_model.h>

#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace flexmbd
{
  /**
   * The substructures of a Transient analysis (Body NAME/Model = Substructure; doc/theory.md
   * Sec. 3.2): the faces of the joints and loads on each one are its interfaces; its reduced
   * model is read from its Reduced model file or reduced from the mesh here, and its flexible
   * modes in its floating frame (Floating frame, as the Multibody analysis' reduced bodies)
   * are handed to the SolidModel before the couplings, from when on the body moves by them.
   * Everything a substructure cannot take is refused here with the file and the entry.
   */
  class TransientSubstructures
  {
  public:
    /** Read, reduce and set up the substructures of @p model (before its couplings). */
    TransientSubstructures(const ModelInput &input, FiniteElementModel &model, std::ostream &out);

    bool
    empty() const
    {
      return names.empty();
    }
    /** The substructures' names, in the order of Bodies. */
    const std::vector<std::string> &
    bodies() const
    {
      return names;
    }
    /** Write the reduced models made in this run to @p directory (BODY.rom.h5). */
    void
    save_reduced(const std::string &directory) const;

  private:
    /** The faces of the joints and loads on the body @p name (its interfaces). */
    std::vector<InterfaceUse>
    interfaces_of(const std::string &name) const;

    const ModelInput                                    &input;
    FiniteElementModel                                  &model;
    std::vector<std::string>                             names;
    std::map<std::string, std::unique_ptr<ReducedModel>> reduced_here;
  };
} // namespace flexmbd
