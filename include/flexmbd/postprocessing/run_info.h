#pragma once

#include <string>
#include <utility>
#include <vector>

namespace flexmbd
{
  /**
   * run_info.json (doc/outputs.md): what ran and how it went. Entries keep the order they were
   * set in; `status` comes first ("running", "completed", "failed", with a "reason" when it
   * failed). Written whole to a temporary file and renamed, so a reader never sees half a file.
   */
  class RunInfo
  {
  public:
    explicit RunInfo(const std::string &file);

    /** Set (or replace) an entry. */
    void
    set(const std::string &key, const std::string &value);
    void
    set(const std::string &key, double value);
    void
    set(const std::string &key, unsigned int value)
    {
      set(key, static_cast<double>(value));
    }

    /** An array of numbers (one per MPI rank, say). */
    void
    set(const std::string &key, const std::vector<double> &values);

    /** Write the file with @p status (and @p reason). */
    void
    write(const std::string &status, const std::string &reason = "") const;

  private:
    void
    set_raw(const std::string &key, const std::string &json_value);

    std::string                                      file;
    std::vector<std::pair<std::string, std::string>> entries; ///< key, JSON text
  };
} // namespace flexmbd
