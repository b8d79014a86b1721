#include <deal.II/base/hdf5.h>

#include <flexmbd/base/input_error.h>
#include <flexmbd/base/text.h>
#include <flexmbd/rom/reduced_model.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include <hdf5.h>

namespace flexmbd
{
  using namespace dealii;

  namespace
  {
    constexpr int format_version = 2;
    /** Format 1 lacks the geometric stiffness; read as "no stiffening". */
    constexpr int oldest_format_version = 1;

    FullMatrix<double>
    points_to_matrix(const std::vector<Point<3>> &points)
    {
      FullMatrix<double> m(points.size(), 3);
      for (unsigned int i = 0; i < points.size(); ++i)
        for (unsigned int d = 0; d < 3; ++d)
          m(i, d) = points[i][d];
      return m;
    }

    std::vector<Point<3>>
    matrix_to_points(const FullMatrix<double> &m)
    {
      std::vector<Point<3>> points(m.m());
      for (unsigned int i = 0; i < m.m(); ++i)
        for (unsigned int d = 0; d < 3; ++d)
          points[i][d] = m(i, d);
      return points;
    }

    const std::vector<std::string> required_attributes = {"format",
                                                          "format_version",
                                                          "body",
                                                          "mesh",
                                                          "youngs_modulus",
                                                          "poissons_ratio",
                                                          "density",
                                                          "degree",
                                                          "n_dofs",
                                                          "n_normal_modes",
                                                          "interfaces"};
    const std::vector<std::string> required_datasets   = {"interface_reference_points",
                                                          "interface_axes",
                                                          "interface_inplane_axes",
                                                          "reduced_mass",
                                                          "reduced_stiffness",
                                                          "modal_transformation",
                                                          "modal_eigenvalues",
                                                          "basis"};

    /**
     * Check with the HDF5 C library that @p file is HDF5 and has every attribute and dataset
     * (deal.II's wrapper aborts instead of throwing when one is missing). Empty: fine.
     */
    std::string
    what_is_missing(const std::string &file)
    {
      H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // no HDF5 diagnostics on the screen
      if (H5Fis_hdf5(file.c_str()) <= 0)
        return "not an HDF5 file";
      const hid_t id = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      if (id < 0)
        return "cannot be opened";
      std::string missing;
      for (const auto &a : required_attributes)
        if (H5Aexists(id, a.c_str()) <= 0)
          missing += " attribute '" + a + "'";
      for (const auto &d : required_datasets)
        if (H5Lexists(id, d.c_str(), H5P_DEFAULT) <= 0)
          missing += " dataset '" + d + "'";
      H5Fclose(id);
      return missing.empty() ? "" : "missing" + missing;
    }

    bool
    dataset_exists(const std::string &file, const std::string &name)
    {
      const hid_t id = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      if (id < 0)
        return false;
      const bool exists = H5Lexists(id, name.c_str(), H5P_DEFAULT) > 0;
      H5Fclose(id);
      return exists;
    }
  } // namespace

  void
  ReducedModel::save(const std::string &file) const
  {
    const std::string partial = file + ".partial";
    {
      HDF5::File h5(partial, HDF5::File::FileAccessMode::create);
      h5.set_attribute("format", std::string("flexmbd reduced model"));
      h5.set_attribute("format_version", format_version);
      h5.set_attribute("body", body);
      h5.set_attribute("mesh", mesh);
      h5.set_attribute("youngs_modulus", youngs_modulus);
      h5.set_attribute("poissons_ratio", poissons_ratio);
      h5.set_attribute("density", density);
      h5.set_attribute("degree", int(degree));
      h5.set_attribute("n_dofs", int(n_dofs));
      h5.set_attribute("n_normal_modes", int(n_normal));
      h5.set_attribute("interfaces", text::join(interface_names));
      h5.write_dataset("interface_reference_points", points_to_matrix(reference_points));
      h5.write_dataset("interface_axes", points_to_matrix(axes));
      h5.write_dataset("interface_inplane_axes", points_to_matrix(inplane_axes));
      h5.write_dataset("reduced_mass", reduced_mass);
      h5.write_dataset("reduced_stiffness", reduced_stiffness);
      h5.write_dataset("modal_transformation", modal_transformation);
      h5.write_dataset("modal_eigenvalues", modal_eigenvalues);
      if (!fixed_interface_frequencies.empty())
        h5.write_dataset("fixed_interface_frequencies", fixed_interface_frequencies);
      FullMatrix<double> T(basis.size(), n_dofs);
      for (unsigned int k = 0; k < basis.size(); ++k)
        for (unsigned int i = 0; i < n_dofs; ++i)
          T(k, i) = basis[k][i];
      h5.write_dataset("basis", T);
      h5.write_dataset("modal_damping_ratios", modal_damping);
      h5.set_attribute("stations", text::join(station_names));
      for (unsigned int s = 0; s < station_names.size(); ++s)
        h5.write_dataset("station_stress_" + station_names[s], station_stresses[s]);
      // The cases' m x m matrices stacked: rows k m .. (k + 1) m - 1 hold case k.
      h5.set_attribute("geometric_load_cases", text::join(geometric_load_cases));
      const unsigned int m = basis.size();
      FullMatrix<double> stacked(geometric_stiffness.size() * m, m);
      for (unsigned int k = 0; k < geometric_stiffness.size(); ++k)
        for (unsigned int i = 0; i < m; ++i)
          for (unsigned int j = 0; j < m; ++j)
            stacked(k * m + i, j) = geometric_stiffness[k](i, j);
      if (!geometric_stiffness.empty())
        h5.write_dataset("geometric_stiffness", stacked);
    }
    std::filesystem::rename(partial, file);
  }

  ReducedModel
  ReducedModel::load(const std::string &file)
  {
    check_input(std::filesystem::exists(file), "reduced model '" + file + "' does not exist");
    const std::string missing = what_is_missing(file);
    check_input(missing.empty(), "reduced model '" + file + "' is corrupt: " + missing);
    ReducedModel r;
    // The file object outlives the try block: deal.II aborts when one is destroyed while an
    // exception is in flight.
    HDF5::File  h5(file, HDF5::File::FileAccessMode::open);
    std::string failure;
    try
      {
        r.file_format_version = h5.get_attribute<int>("format_version");
        if (h5.get_attribute<std::string>("format") != "flexmbd reduced model" ||
            r.file_format_version < oldest_format_version || r.file_format_version > format_version)
          throw std::runtime_error("not a flexmbd reduced model of format " +
                                   std::to_string(oldest_format_version) + " to " +
                                   std::to_string(format_version));
        r.body             = h5.get_attribute<std::string>("body");
        r.mesh             = h5.get_attribute<std::string>("mesh");
        r.youngs_modulus   = h5.get_attribute<double>("youngs_modulus");
        r.poissons_ratio   = h5.get_attribute<double>("poissons_ratio");
        r.density          = h5.get_attribute<double>("density");
        r.degree           = h5.get_attribute<int>("degree");
        r.n_dofs           = h5.get_attribute<int>("n_dofs");
        r.n_normal         = h5.get_attribute<int>("n_normal_modes");
        r.interface_names  = text::split(h5.get_attribute<std::string>("interfaces"), ',');
        r.reference_points = matrix_to_points(
            h5.open_dataset("interface_reference_points").read<FullMatrix<double>>());
        r.axes = matrix_to_points(h5.open_dataset("interface_axes").read<FullMatrix<double>>());
        r.inplane_axes =
            matrix_to_points(h5.open_dataset("interface_inplane_axes").read<FullMatrix<double>>());
        r.reduced_mass         = h5.open_dataset("reduced_mass").read<FullMatrix<double>>();
        r.reduced_stiffness    = h5.open_dataset("reduced_stiffness").read<FullMatrix<double>>();
        r.modal_transformation = h5.open_dataset("modal_transformation").read<FullMatrix<double>>();
        r.modal_eigenvalues    = h5.open_dataset("modal_eigenvalues").read<std::vector<double>>();
        if (r.n_normal > 0)
          r.fixed_interface_frequencies =
              h5.open_dataset("fixed_interface_frequencies").read<std::vector<double>>();
        r.modal_damping = h5.open_dataset("modal_damping_ratios").read<std::vector<double>>();
        const std::string stations = h5.get_attribute<std::string>("stations");
        if (!stations.empty())
          r.station_names = text::split(stations, ',');
        for (const auto &name : r.station_names)
          if (!dataset_exists(file, "station_stress_" + name))
            throw std::runtime_error("missing dataset 'station_stress_" + name + "'");
        for (const auto &name : r.station_names)
          r.station_stresses.push_back(
              h5.open_dataset("station_stress_" + name).read<FullMatrix<double>>());
        if (r.file_format_version >= 2)
          {
            const std::string cases = h5.get_attribute<std::string>("geometric_load_cases");
            if (!cases.empty())
              {
                r.geometric_load_cases = text::split(cases, ',');
                if (!dataset_exists(file, "geometric_stiffness"))
                  throw std::runtime_error("missing dataset 'geometric_stiffness'");
                const auto stacked =
                    h5.open_dataset("geometric_stiffness").read<FullMatrix<double>>();
                const unsigned int m = stacked.n();
                if (stacked.m() != r.geometric_load_cases.size() * m)
                  throw std::runtime_error(
                      "dataset 'geometric_stiffness' has " + std::to_string(stacked.m()) +
                      " rows for " + std::to_string(r.geometric_load_cases.size()) + " load cases");
                for (unsigned int k = 0; k < r.geometric_load_cases.size(); ++k)
                  {
                    FullMatrix<double> Kk(m, m);
                    for (unsigned int i = 0; i < m; ++i)
                      for (unsigned int j = 0; j < m; ++j)
                        Kk(i, j) = stacked(k * m + i, j);
                    r.geometric_stiffness.push_back(std::move(Kk));
                  }
              }
          }
        const auto T = h5.open_dataset("basis").read<FullMatrix<double>>();
        for (unsigned int k = 0; k < T.m(); ++k)
          {
            Vector<double> column(T.n());
            for (unsigned int i = 0; i < T.n(); ++i)
              column[i] = T(k, i);
            r.basis.push_back(std::move(column));
          }
      }
    catch (const std::exception &e)
      {
        failure = text::trim(std::string(e.what()).substr(0, 300));
      }
    check_input(failure.empty(), "reduced model '" + file + "' cannot be read: " + failure);
    const unsigned int m  = r.reduced_mass.m();
    const bool consistent = m == r.n_boundary() + r.n_normal && r.reduced_stiffness.m() == m &&
                            r.modal_transformation.m() == m && r.modal_eigenvalues.size() == m &&
                            r.basis.size() == m &&
                            r.reference_points.size() * 6 == r.n_boundary() &&
                            (r.geometric_stiffness.empty() ||
                             (r.geometric_stiffness[0].m() == m &&
                              r.geometric_stiffness.size() == 6 + 6 * r.reference_points.size())) &&
                            (m == 0 || r.basis[0].size() == r.n_dofs);
    check_input(consistent,
                "reduced model '" + file +
                    "' is inconsistent: sizes of its matrices, basis and "
                    "interfaces do not match (corrupt or truncated file)");
    return r;
  }
} // namespace flexmbd

namespace flexmbd
{
  namespace
  {
    bool
    same_value(const double a, const double b)
    {
      return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b));
    }
  } // namespace

  void
  ReducedModel::check_matches(const std::string &body_name,
                              const unsigned int n_fe_dofs,
                              const unsigned int fe_degree,
                              const double       E,
                              const double       nu,
                              const double       rho) const
  {
    check_input(body == body_name, "holds body '" + body + "'");
    check_input(n_dofs == n_fe_dofs && degree == fe_degree,
                "was reduced from another mesh (" + std::to_string(n_dofs) +
                    " DoFs, this mesh has " + std::to_string(n_fe_dofs) + ")");
    check_input(same_value(youngs_modulus, E) && same_value(poissons_ratio, nu) &&
                    same_value(density, rho),
                "was reduced with another material");
    const unsigned int b = size(), n_if = interface_names.size();
    bool               ok = modal_transformation.m() == b && modal_transformation.n() == b &&
              modal_eigenvalues.size() == b && modal_damping.size() == b && basis.size() == b &&
              reference_points.size() == n_if && axes.size() == n_if &&
              inplane_axes.size() == n_if && b >= 6 * n_if;
    for (const auto &t : basis)
      ok = ok && t.size() == n_fe_dofs;
    check_input(ok, "is inconsistent (matrix, mode and interface sizes differ)");
  }

  int
  ReducedModel::find_interface(const std::string &face) const
  {
    for (unsigned int i = 0; i < interface_names.size(); ++i)
      if (interface_names[i] == face)
        return i;
    return -1;
  }

  std::string
  ReducedModel::interface_list() const
  {
    std::string list;
    for (const auto &i : interface_names)
      list += (list.empty() ? "" : ", ") + i;
    return list;
  }
} // namespace flexmbd
