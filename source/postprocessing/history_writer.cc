#include <flexmbd/base/input_error.h>
#include <flexmbd/postprocessing/history_writer.h>

#include <iomanip>

namespace flexmbd
{
  HistoryWriter::HistoryWriter(const std::string              &file,
                               const std::vector<std::string> &provenance,
                               const std::vector<std::string> &columns)
      : out(file)
      , n_columns(columns.size())
  {
    check_input(static_cast<bool>(out), "cannot write '" + file + "'");
    for (const auto &line : provenance)
      out << "# " << line << '\n';
    for (std::size_t i = 0; i < columns.size(); ++i)
      out << (i ? "," : "") << columns[i];
    out << '\n' << std::flush;
  }

  void
  HistoryWriter::write_row(const std::vector<double> &row)
  {
    if (row.size() != n_columns)
      throw std::logic_error("HistoryWriter: row size does not match the header");
    out << std::setprecision(12);
    for (std::size_t i = 0; i < row.size(); ++i)
      out << (i ? "," : "") << row[i];
    out << '\n' << std::flush;
  }
} // namespace flexmbd
