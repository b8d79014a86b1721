#include <flexmbd/base/input_error.h>
#include <flexmbd/postprocessing/history_recorder.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace flexmbd
{
  void
  HistoryRecorder::add_column(const std::string      &name,
                              const std::string      &unit,
                              std::function<double()> compute)
  {
    add_columns({name}, {unit}, [compute](double *values) { values[0] = compute(); });
  }

  void
  HistoryRecorder::add_columns(const std::vector<std::string> &new_names,
                               const std::vector<std::string> &new_units,
                               GroupFunction                   compute)
  {
    if (writer)
      throw std::logic_error("HistoryRecorder: columns added after the header was written");
    if (new_names.size() != new_units.size())
      throw std::logic_error("HistoryRecorder: one unit per column");
    groups.push_back({names.size(), new_names.size(), std::move(compute)});
    names.insert(names.end(), new_names.begin(), new_names.end());
    units.insert(units.end(), new_units.begin(), new_units.end());
  }

  void
  HistoryRecorder::open(const std::string &file, const std::vector<std::string> &provenance)
  {
    std::vector<std::string> lines     = provenance;
    std::string              unit_line = "column units:";
    for (std::size_t i = 0; i < names.size(); ++i)
      unit_line += (i ? ", " : " ") + names[i] + " [" + units[i] + "]";
    lines.push_back(unit_line);
    writer = std::make_unique<HistoryWriter>(file, lines, names);
    row.assign(names.size(), 0.0);
  }

  void
  HistoryRecorder::resume(const std::string  &file,
                          const unsigned long bytes,
                          const std::string  &note)
  {
    writer = std::make_unique<HistoryWriter>(file, bytes, note, names.size());
    row.assign(names.size(), 0.0);
  }

  unsigned long
  HistoryRecorder::bytes_written() const
  {
    return writer ? writer->size() : 0;
  }

  void
  HistoryRecorder::write_row()
  {
    for (const auto &g : groups)
      g.compute(row.data() + g.first);
    // A value that is not finite ends the run here, before the row: the file keeps only
    // complete, finite rows.
    for (std::size_t i = 0; i < row.size(); ++i)
      if (!std::isfinite(row[i]))
        {
          std::ostringstream why;
          why << "history column " << names[i] << " is not finite (" << row[i] << ") at "
              << names[0] << " = " << row[0];
          throw SolverError(why.str());
        }
    writer->write_row(row);
  }
} // namespace flexmbd
