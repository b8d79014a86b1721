#pragma once

#include <fstream>
#include <string>
#include <vector>

namespace flexmbd
{
  /**
   * history.csv: `#` provenance lines, one header row of column names, then one row per output
   * time, appended and flushed so a run that stops keeps every row written (doc/outputs.md).
   */
  class HistoryWriter
  {
  public:
    HistoryWriter(const std::string              &file,
                  const std::vector<std::string> &provenance,
                  const std::vector<std::string> &columns);

    /** Append one row; its size must match the header. */
    void
    write_row(const std::vector<double> &row);

  private:
    std::ofstream out;
    std::size_t   n_columns;
  };
} // namespace flexmbd
