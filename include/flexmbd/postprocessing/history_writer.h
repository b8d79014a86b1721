#pragma once

#include <string>
#include <vector>

namespace flexmbd
{
  /**
   * history.csv: `#` provenance lines, one header row of column names, then one row per output
   * time (doc/outputs.md). Each row is formatted whole and handed to the system in one write,
   * so a run that stops, even by kill -9, leaves only complete rows.
   */
  class HistoryWriter
  {
  public:
    /** A new file: the provenance lines and the header. */
    HistoryWriter(const std::string              &file,
                  const std::vector<std::string> &provenance,
                  const std::vector<std::string> &columns);

    /**
     * Continue @p file (a restart): cut it back to its first @p bytes (what it held when the
     * checkpoint was written) and append the line `# @p note`. An InputError when the file is
     * missing or shorter.
     */
    HistoryWriter(const std::string &file,
                  unsigned long      bytes,
                  const std::string &note,
                  std::size_t        n_columns);

    ~HistoryWriter();
    HistoryWriter(const HistoryWriter &) = delete;
    HistoryWriter &
    operator=(const HistoryWriter &) = delete;

    /** Append one row; its size must match the header. */
    void
    write_row(const std::vector<double> &row);

    /** Bytes in the file so far. */
    unsigned long
    size() const
    {
      return bytes;
    }

  private:
    void
    append(const std::string &text);

    std::string   file;
    bool          writes = true; ///< rank 0 writes; the others count the bytes only
    int           fd     = -1;
    std::size_t   n_columns;
    unsigned long bytes = 0;
  };
} // namespace flexmbd
