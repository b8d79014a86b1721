#include <flexmbd/base/input_error.h>
#include <flexmbd/base/root_process.h>
#include <flexmbd/postprocessing/history_writer.h>

#include <cerrno>
#include <cstring>
#include <iomanip>
#include <sstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace flexmbd
{
  HistoryWriter::HistoryWriter(const std::string              &file,
                               const std::vector<std::string> &provenance,
                               const std::vector<std::string> &columns)
      : file(file)
      , writes(is_root_process(MPI_COMM_WORLD))
      , fd(writes ? ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644) : -1)
      , n_columns(columns.size())
  {
    check_input(!writes || fd >= 0, "cannot write '" + file + "': " + std::strerror(errno));
    std::string header;
    for (const auto &line : provenance)
      header += "# " + line + '\n';
    for (std::size_t i = 0; i < columns.size(); ++i)
      header += (i ? "," : "") + columns[i];
    append(header + '\n');
  }

  HistoryWriter::HistoryWriter(const std::string  &file,
                               const unsigned long kept,
                               const std::string  &note,
                               const std::size_t   n_columns)
      : file(file)
      , writes(is_root_process(MPI_COMM_WORLD))
      , fd(writes ? ::open(file.c_str(), O_WRONLY) : -1)
      , n_columns(n_columns)
  {
    if (!writes)
      {
        bytes = kept;
        append("# " + note + '\n');
        return;
      }
    check_input(fd >= 0,
                "cannot continue '" + file + "' from the checkpoint: " + std::strerror(errno));
    struct stat status;
    ::fstat(fd, &status);
    if (static_cast<unsigned long>(status.st_size) < kept)
      {
        ::close(fd);
        throw InputError("'" + file + "' holds " + std::to_string(status.st_size) +
                         " bytes, fewer than the " + std::to_string(kept) +
                         " it held at the checkpoint: it is not the history of that run");
      }
    // Rows written after the checkpoint are dropped: the restart writes them again.
    check_input(::ftruncate(fd, kept) == 0 && ::lseek(fd, 0, SEEK_END) >= 0,
                "cannot cut '" + file + "' back to the checkpoint: " + std::strerror(errno));
    bytes = kept;
    append("# " + note + '\n');
  }

  HistoryWriter::~HistoryWriter()
  {
    if (fd >= 0)
      ::close(fd);
  }

  void
  HistoryWriter::append(const std::string &text)
  {
    if (!writes)
      {
        // The other ranks count what rank 0 writes, so their checkpoints agree.
        bytes += text.size();
        return;
      }
    std::size_t done = 0;
    while (done < text.size())
      {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR)
          continue; // a signal arrived while writing: go on
        if (n <= 0)
          throw SolverError("cannot write to '" + file + "': " + std::strerror(errno));
        done += static_cast<std::size_t>(n);
      }
    bytes += text.size();
  }

  void
  HistoryWriter::write_row(const std::vector<double> &row)
  {
    if (row.size() != n_columns)
      throw std::logic_error("HistoryWriter: row size does not match the header");
    std::ostringstream line;
    line << std::setprecision(12);
    for (std::size_t i = 0; i < row.size(); ++i)
      line << (i ? "," : "") << row[i];
    line << '\n';
    append(line.str());
  }
} // namespace flexmbd
