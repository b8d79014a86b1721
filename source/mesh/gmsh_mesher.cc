#include <flexmbd/base/input_error.h>
#include <flexmbd/mesh/gmsh_mesher.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <unistd.h>

namespace flexmbd
{
  namespace fs = std::filesystem;

  std::string
  GmshMesher::mesh(const std::string                   &geo_file,
                   const std::map<std::string, double> &parameters,
                   const std::string                   &cache_dir)
  {
    check_input(fs::exists(geo_file), "'" + geo_file + "' does not exist");

    std::ostringstream tag;
    std::ostringstream set_numbers;
    for (const auto &[name, value] : parameters)
      {
        tag << '.' << name << '=' << value;
        set_numbers << " -setnumber " << name << ' ' << value;
      }
    const fs::path geo(geo_file);
    const fs::path dir = cache_dir.empty() ? geo.parent_path() : fs::path(cache_dir);
    fs::create_directories(dir.empty() ? fs::path(".") : dir);
    const fs::path msh = dir / (geo.stem().string() + tag.str() + ".msh");

    if (fs::exists(msh) && fs::last_write_time(msh) >= fs::last_write_time(geo))
      return msh.string();

    const fs::path    tmp = dir / (msh.filename().string() + ".tmp" + std::to_string(::getpid()));
    const fs::path    log = dir / (msh.filename().string() + ".log" + std::to_string(::getpid()));
    const std::string command = "gmsh -3 -format msh41 -v 2" + set_numbers.str() + " '" +
                                geo.string() + "' -o '" + tmp.string() + "' > '" + log.string() +
                                "' 2>&1";
    const int status = std::system(command.c_str());
    if (status != 0 || !fs::exists(tmp))
      {
        std::ostringstream message;
        message << "gmsh failed on '" << geo_file << "' (command: " << command << ")";
        if (fs::exists(log))
          {
            std::FILE *f = std::fopen(log.c_str(), "r");
            char       buffer[2048];
            const auto n = f ? std::fread(buffer, 1, sizeof(buffer) - 1, f) : 0;
            if (f)
              std::fclose(f);
            buffer[n] = '\0';
            message << "; gmsh said: " << buffer;
          }
        fs::remove(tmp);
        fs::remove(log);
        throw InputError(message.str());
      }
    fs::remove(log);
    fs::rename(tmp, msh);
    return msh.string();
  }
} // namespace flexmbd
