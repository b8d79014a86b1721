#include <flexmbd/base/checkpoint.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/root_process.h>

#include <algorithm>
#include <filesystem>

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

namespace flexmbd
{
  namespace
  {
    const std::string format_name    = "flexmbd checkpoint";
    const double      format_version = 1;
    const std::string prefix         = "checkpoint-";
    const std::string suffix         = ".h5";

    /** The sequence number in checkpoint-<n>.h5, or -1 for another file. */
    long
    sequence_of(const std::filesystem::path &file)
    {
      const std::string name = file.filename().string();
      if (name.size() <= prefix.size() + suffix.size() || name.rfind(prefix, 0) != 0 ||
          name.substr(name.size() - suffix.size()) != suffix)
        return -1;
      const std::string digits =
          name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
      if (digits.find_first_not_of("0123456789") != std::string::npos)
        return -1;
      return std::stol(digits);
    }

    /** The checkpoint files of @p folder, oldest first. */
    std::vector<std::filesystem::path>
    checkpoint_files(const std::filesystem::path &folder)
    {
      std::vector<std::pair<long, std::filesystem::path>> found;
      std::error_code                                     ec;
      if (std::filesystem::is_directory(folder, ec))
        for (const auto &entry : std::filesystem::directory_iterator(folder))
          if (const long n = sequence_of(entry.path()); n >= 0)
            found.emplace_back(n, entry.path());
      std::sort(found.begin(), found.end());
      std::vector<std::filesystem::path> files;
      for (const auto &f : found)
        files.push_back(f.second);
      return files;
    }

    /** fsync a file or a folder, so what was written survives a power cut. */
    void
    sync_to_disk(const std::string &path)
    {
      const int fd = ::open(path.c_str(), O_RDONLY);
      if (fd < 0)
        return;
      ::fsync(fd);
      ::close(fd);
    }

    void
    write_string(const hid_t        file,
                 const hid_t        lcpl,
                 const std::string &name,
                 const std::string &value)
    {
      const hid_t type = H5Tcopy(H5T_C_S1);
      H5Tset_size(type, std::max<std::size_t>(value.size(), 1));
      const hid_t space = H5Screate(H5S_SCALAR);
      const hid_t set = H5Dcreate2(file, name.c_str(), type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
      std::string padded = value.empty() ? std::string(1, '\0') : value;
      H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, padded.data());
      H5Dclose(set);
      H5Sclose(space);
      H5Tclose(type);
    }

    void
    write_array(const hid_t                file,
                const hid_t                lcpl,
                const std::string         &name,
                const std::vector<double> &values)
    {
      const hsize_t n     = values.size();
      const hid_t   space = n ? H5Screate_simple(1, &n, nullptr) : H5Screate(H5S_NULL);
      const hid_t   set =
          H5Dcreate2(file, name.c_str(), H5T_NATIVE_DOUBLE, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
      if (n)
        H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
      H5Dclose(set);
      H5Sclose(space);
    }

    struct Reading
    {
      hid_t                                       file;
      std::map<std::string, std::vector<double>> *arrays;
      std::map<std::string, std::string>         *texts;
    };

    herr_t
    read_object(hid_t, const char *name, const H5L_info_t *, void *data)
    {
      auto       &r      = *static_cast<Reading *>(data);
      const hid_t object = H5Oopen(r.file, name, H5P_DEFAULT);
      if (object < 0)
        return -1;
      const bool is_dataset = H5Iget_type(object) == H5I_DATASET;
      H5Oclose(object);
      if (!is_dataset)
        return 0;
      const hid_t set    = H5Dopen2(r.file, name, H5P_DEFAULT);
      const hid_t type   = H5Dget_type(set);
      const hid_t space  = H5Dget_space(set);
      herr_t      status = 0;
      if (H5Tget_class(type) == H5T_STRING)
        {
          std::string value(H5Tget_size(type), '\0');
          status = H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, value.data());
          value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
          (*r.texts)[name] = value;
        }
      else
        {
          const hssize_t      n = H5Sget_simple_extent_npoints(space);
          std::vector<double> values(n > 0 ? n : 0);
          if (n > 0)
            status = H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
          (*r.arrays)[name] = std::move(values);
        }
      H5Sclose(space);
      H5Tclose(type);
      H5Dclose(set);
      return status < 0 ? -1 : 0;
    }
  } // namespace

  void
  Checkpoint::put(const std::string &name, const std::vector<double> &values)
  {
    arrays[name] = values;
  }

  void
  Checkpoint::put(const std::string &name, const dealii::Vector<double> &values)
  {
    arrays[name].assign(values.begin(), values.end());
  }

  void
  Checkpoint::put(const std::string &name, const FieldVector &values)
  {
    // Owned ranges are contiguous and ordered by rank: gathered, they are the global order.
    const std::vector<double> owned(values.begin(), values.begin() + values.locally_owned_size());
    const auto parts = dealii::Utilities::MPI::all_gather(values.get_mpi_communicator(), owned);
    auto      &all   = arrays[name];
    all.clear();
    for (const auto &part : parts)
      all.insert(all.end(), part.begin(), part.end());
  }

  void
  Checkpoint::put(const std::string &name, const double value)
  {
    arrays[name] = {value};
  }

  void
  Checkpoint::put_text(const std::string &name, const std::string &value)
  {
    texts[name] = value;
  }

  void
  Checkpoint::merge(const Checkpoint &other)
  {
    for (const auto &[name, values] : other.arrays)
      arrays[name] = values;
    for (const auto &[name, value] : other.texts)
      texts[name] = value;
  }

  bool
  Checkpoint::has(const std::string &name) const
  {
    return arrays.count(name) > 0;
  }

  const std::vector<double> &
  Checkpoint::get(const std::string &name) const
  {
    const auto it = arrays.find(name);
    check_input(it != arrays.end(),
                "the checkpoint " + source + " has no '" + name +
                    "': it was written by another version or another kind of run");
    return it->second;
  }

  void
  Checkpoint::get(const std::string &name, dealii::Vector<double> &values) const
  {
    const auto &a = get(name);
    values.reinit(a.size());
    std::copy(a.begin(), a.end(), values.begin());
  }

  void
  Checkpoint::get(const std::string &name, FieldVector &values) const
  {
    const auto &a = get(name);
    check_input(a.size() == values.size(),
                "the checkpoint " + source + " has " + std::to_string(a.size()) + " values in '" +
                    name + "', the model " + std::to_string(values.size()));
    const auto first = values.get_partitioner()->local_range().first;
    for (unsigned int i = 0; i < values.locally_owned_size(); ++i)
      values.local_element(i) = a[first + i];
  }

  double
  Checkpoint::number(const std::string &name) const
  {
    const auto &a = get(name);
    check_input(a.size() == 1, "the checkpoint " + source + ": '" + name + "' is not a number");
    return a[0];
  }

  std::string
  Checkpoint::text(const std::string &name) const
  {
    const auto it = texts.find(name);
    return it == texts.end() ? std::string() : it->second;
  }

  std::string
  Checkpoint::write(const std::string &directory, const unsigned long sequence) const
  {
    // Rank 0 writes; a failure there is thrown on every rank.
    std::string file;
    if (!is_distributed(MPI_COMM_WORLD))
      return write_file(directory, sequence);
    run_on_rank_zero(MPI_COMM_WORLD, [&]() { file = write_file(directory, sequence); });
    return dealii::Utilities::MPI::broadcast(MPI_COMM_WORLD, file);
  }

  std::string
  Checkpoint::write_file(const std::string &directory, const unsigned long sequence) const
  {
    const std::filesystem::path folder = std::filesystem::path(directory) / "checkpoints";
    std::error_code             ec;
    std::filesystem::create_directories(folder, ec);
    if (ec)
      throw SolverError("cannot create the checkpoint folder " + folder.string() + ": " +
                        ec.message());
    const std::string file    = (folder / (prefix + std::to_string(sequence) + suffix)).string();
    const std::string partial = file + ".partial";
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // errors are reported here, not by HDF5
    const hid_t h5 = H5Fcreate(partial.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (h5 < 0)
      throw SolverError("cannot write the checkpoint " + partial);
    const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    write_string(h5, lcpl, "format", format_name);
    write_array(h5, lcpl, "format_version", {format_version});
    for (const auto &[name, value] : texts)
      write_string(h5, lcpl, name, value);
    for (const auto &[name, values] : arrays)
      write_array(h5, lcpl, name, values);
    H5Pclose(lcpl);
    if (H5Fclose(h5) < 0)
      throw SolverError("cannot write the checkpoint " + partial + " (disk full?)");
    sync_to_disk(partial);
    std::filesystem::rename(partial, file);
    sync_to_disk(folder.string());
    // Keep the newest two: the one just written and the one before it.
    auto files = checkpoint_files(folder);
    for (std::size_t i = 0; i + 2 < files.size(); ++i)
      std::filesystem::remove(files[i], ec);
    return file;
  }

  void
  Checkpoint::discard_all(const std::string &directory)
  {
    const auto discard = [&]() {
      std::error_code ec;
      for (const auto &file : checkpoint_files(std::filesystem::path(directory) / "checkpoints"))
        std::filesystem::remove(file, ec);
    };
    if (!is_distributed(MPI_COMM_WORLD))
      discard();
    else
      run_on_rank_zero(MPI_COMM_WORLD, discard);
  }

  std::string
  Checkpoint::newest(const std::string &directory)
  {
    const auto files = checkpoint_files(std::filesystem::path(directory) / "checkpoints");
    return files.empty() ? std::string() : files.back().string();
  }

  Checkpoint
  Checkpoint::read(const std::string &file)
  {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    check_input(H5Fis_hdf5(file.c_str()) > 0, "the checkpoint " + file + " is not an HDF5 file");
    const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    check_input(h5 >= 0, "cannot read the checkpoint " + file);
    Checkpoint c;
    c.source = file;
    Reading      r{h5, &c.arrays, &c.texts};
    const herr_t status = H5Lvisit(h5, H5_INDEX_NAME, H5_ITER_NATIVE, read_object, &r);
    H5Fclose(h5);
    check_input(status >= 0, "cannot read the checkpoint " + file + " (corrupt)");
    check_input(c.text("format") == format_name && c.has("format_version") &&
                    c.number("format_version") == format_version,
                "the file " + file + " is not a flexmbd checkpoint of format version 1");
    return c;
  }
} // namespace flexmbd
