#include <flexmbd/base/input_error.h>
#include <flexmbd/mesh/physical_names.h>

#include <fstream>
#include <sstream>

namespace flexmbd
{
  PhysicalNames::PhysicalNames(const std::string &msh_file)
      : file(msh_file)
  {
    std::ifstream in(msh_file);
    check_input(static_cast<bool>(in), "cannot open mesh file '" + msh_file + "'");
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("$PhysicalNames", 0) == 0)
        {
          unsigned int n = 0;
          in >> n;
          for (unsigned int i = 0; i < n; ++i)
            {
              unsigned int dim, tag;
              in >> dim >> tag;
              std::getline(in, line);
              const auto first = line.find('"');
              const auto last  = line.rfind('"');
              check_input(first != std::string::npos && last > first,
                          "mesh file '" + msh_file + "': malformed $PhysicalNames entry");
              groups[line.substr(first + 1, last - first - 1)] = {dim, tag};
            }
          break;
        }
  }

  bool
  PhysicalNames::has(const std::string &name, const unsigned int dim) const
  {
    const auto it = groups.find(name);
    return it != groups.end() && it->second.first == dim;
  }

  std::map<std::string, unsigned int>
  PhysicalNames::names(const unsigned int dim) const
  {
    std::map<std::string, unsigned int> result;
    for (const auto &[name, dim_tag] : groups)
      if (dim_tag.first == dim)
        result[name] = dim_tag.second;
    return result;
  }

  unsigned int
  PhysicalNames::tag(const std::string &name,
                     const unsigned int dim,
                     const std::string &context) const
  {
    if (has(name, dim))
      return groups.at(name).second;
    const std::string  kind = dim == 3 ? "volume" : "surface";
    std::ostringstream known;
    for (const auto &[n, t] : names(dim))
      known << (known.tellp() > 0 ? ", " : "") << n;
    if (known.tellp() == 0)
      known << "no " << kind << " groups";
    check_input(!name.empty(),
                context + ": empty; name a " + kind + " physical group of mesh '" + file +
                    "' (it has: " + known.str() + ")");
    throw InputError(context + ": no " + kind + " physical group named '" + name + "' in mesh '" +
                     file + "' (it has: " + known.str() + ")");
  }

  std::string
  PhysicalNames::listing() const
  {
    std::ostringstream all;
    for (const auto &[name, dim_tag] : groups)
      all << (all.tellp() > 0 ? ", " : "") << name << " ("
          << (dim_tag.first == 3   ? "volume"
              : dim_tag.first == 2 ? "surface"
                                   : "curve/point")
          << ")";
    return groups.empty() ? std::string("no physical groups") : all.str();
  }
} // namespace flexmbd
