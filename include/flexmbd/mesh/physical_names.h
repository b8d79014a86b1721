#pragma once

#include <map>
#include <string>

namespace flexmbd
{
  /**
   * The `$PhysicalNames` block of a msh file: name -> (dimension, tag). deal.II's stream reader
   * keeps only the numeric tags (as material and boundary ids), so the names a .prm uses are
   * mapped to ids here.
   */
  class PhysicalNames
  {
  public:
    /** Read the block from @p msh_file; a file without one gives an empty map. */
    explicit PhysicalNames(const std::string &msh_file);

    /** Tag of the @p dim-dimensional group @p name; throws an InputError listing the known ones. */
    unsigned int
    tag(const std::string &name, unsigned int dim, const std::string &context) const;

    bool
    has(const std::string &name, unsigned int dim) const;

    /** Every group with its kind, "BAR (volume), BAR_LEFT (surface)", for error messages. */
    std::string
    listing() const;

    /** All names of dimension @p dim with their tags. */
    std::map<std::string, unsigned int>
    names(unsigned int dim) const;

  private:
    std::string                                                  file;
    std::map<std::string, std::pair<unsigned int, unsigned int>> groups;
  };
} // namespace flexmbd
