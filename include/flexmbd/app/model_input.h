#pragma once

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

namespace flexmbd
{
  /**
   * The .prm file of a model: declares every entry (with its unit, range and effect), reads
   * the file in two passes (first the name lists — Bodies, Probes, ... — then the named
   * subsections they call for: `subsection Body P`), applies `--set` overrides and reports
   * any mistake as an InputError naming the file, line and entry.
   */
  class ModelInput
  {
  public:
    /**
     * @param file       the .prm file
     * @param overrides  "Subsection/Entry=value" strings from --set
     */
    ModelInput(const std::string &file, const std::vector<std::string> &overrides);

    /** Every entry with its documentation, named sections shown once under the name NAME. */
    static void
    print_parameters(std::ostream &out);

    /** Value of the entry at @p path ("Time integration/End time"). */
    std::string
    get(const std::string &path) const;
    double
    get_double(const std::string &path) const;
    int
    get_integer(const std::string &path) const;
    bool
    get_bool(const std::string &path) const;
    /** A comma-separated list entry, trimmed. */
    std::vector<std::string>
    get_list(const std::string &path) const;

    /** Path of a file named in the entry @p path, relative to the .prm file's folder. */
    std::string
    get_path(const std::string &path) const;

    /** The .prm file this came from. */
    const std::string &
    file() const
    {
      return input_file;
    }
    /** Write the effective parameters (defaults filled in) as a .prm. */
    void
    write_effective(const std::string &file) const;

    /** The name lists, each with the subsection prefix they declare. */
    static const std::vector<std::pair<std::string, std::string>> &
    named_sections();

  private:
    static void
    declare(dealii::ParameterHandler &prm, const std::vector<std::vector<std::string>> &names);

    std::string                      input_file;
    std::string                      input_dir;
    mutable dealii::ParameterHandler prm;
  };
} // namespace flexmbd
