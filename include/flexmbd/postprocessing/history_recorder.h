#pragma once

#include <flexmbd/postprocessing/history_writer.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace flexmbd
{
  /**
   * The columns of history.csv, each registered once with its name, its unit and how it is
   * computed (doc/outputs.md). A row is the columns' values in the order they were registered,
   * so the header and the values cannot drift apart. A group of columns that one evaluation
   * gives together (a probe's displacement and velocity) is registered as one group.
   */
  class HistoryRecorder
  {
  public:
    /** Fills the values of a group, in the order of its names. */
    using GroupFunction = std::function<void(double *values)>;

    /** One column: @p compute returns its value at the current state. */
    void
    add_column(const std::string &name, const std::string &unit, std::function<double()> compute);

    /** Columns computed together: @p compute fills names.size() values. */
    void
    add_columns(const std::vector<std::string> &names,
                const std::vector<std::string> &units,
                GroupFunction                   compute);

    /** Write the header (provenance lines, the units line, the names) to @p file. */
    void
    open(const std::string &file, const std::vector<std::string> &provenance);

    /** Continue @p file from a checkpoint: keep its first @p bytes, append `# @p note`. */
    void
    resume(const std::string &file, unsigned long bytes, const std::string &note);

    /** Bytes written to the file so far (0 before open). */
    unsigned long
    bytes_written() const;

    /** Evaluate every column and append one row; a value that is not finite throws a
     *  SolverError naming the column and the time, and the row is not written. */
    void
    write_row();

    const std::vector<std::string> &
    column_names() const
    {
      return names;
    }

  private:
    struct Group
    {
      std::size_t   first, size;
      GroupFunction compute;
    };
    std::vector<std::string>       names, units;
    std::vector<Group>             groups;
    std::vector<double>            row;
    std::unique_ptr<HistoryWriter> writer;
  };
} // namespace flexmbd
