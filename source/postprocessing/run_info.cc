#include <flexmbd/base/input_error.h>
#include <flexmbd/base/root_process.h>
#include <flexmbd/postprocessing/run_info.h>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace flexmbd
{
  namespace
  {
    std::string
    quoted(const std::string &s)
    {
      std::string q = "\"";
      for (const char c : s)
        if (c == '"' || c == '\\')
          q += std::string("\\") + c;
        else if (c == '\n')
          q += "\\n";
        else
          q += c;
      return q + "\"";
    }
  } // namespace

  RunInfo::RunInfo(const std::string &file)
      : file(file)
  {
  }

  void
  RunInfo::set_raw(const std::string &key, const std::string &json_value)
  {
    for (auto &e : entries)
      if (e.first == key)
        {
          e.second = json_value;
          return;
        }
    entries.emplace_back(key, json_value);
  }

  void
  RunInfo::set(const std::string &key, const std::string &value)
  {
    set_raw(key, quoted(value));
  }

  void
  RunInfo::set(const std::string &key, const double value)
  {
    std::ostringstream s;
    s << std::setprecision(10) << value;
    set_raw(key, s.str());
  }

  void
  RunInfo::set(const std::string &key, const std::vector<double> &values)
  {
    std::ostringstream s;
    s << std::setprecision(10) << '[';
    for (std::size_t i = 0; i < values.size(); ++i)
      s << (i ? ", " : "") << values[i];
    set_raw(key, s.str() + ']');
  }

  void
  RunInfo::write(const std::string &status, const std::string &reason) const
  {
    if (!is_root_process(MPI_COMM_WORLD))
      return; // one file per run, rank 0's
    const std::string temporary = file + ".tmp";
    {
      std::ofstream out(temporary);
      check_input(static_cast<bool>(out), "cannot write '" + file + "'");
      out << "{\n  \"status\": " << quoted(status);
      if (!reason.empty())
        out << ",\n  \"reason\": " << quoted(reason);
      for (const auto &[key, value] : entries)
        out << ",\n  " << quoted(key) << ": " << value;
      out << "\n}\n";
    }
    std::filesystem::rename(temporary, file);
  }
} // namespace flexmbd
