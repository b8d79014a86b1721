#include <flexmbd/app/model_components.h>

namespace flexmbd
{
  namespace
  {
    template <typename Parameters>
    std::vector<Parameters>
    parse_list(const ModelInput &input, const std::string &list)
    {
      std::vector<Parameters> items;
      for (const auto &name : input.get_list(list))
        {
          items.emplace_back();
          items.back().parse(input, name);
        }
      return items;
    }
  } // namespace

  void
  ModelComponents::declare(dealii::ParameterHandler                    &prm,
                           const std::vector<std::vector<std::string>> &names)
  {
    const std::vector<void (*)(dealii::ParameterHandler &)> declarers = {
        &BodyParameters::declare,
        &AmplitudeParameters::declare,
        &BoundaryConditionParameters::declare,
        &LoadParameters::declare,
        &ProbeParameters::declare,
        &StationParameters::declare,
        &JointParameters::declare};
    for (std::size_t k = 0; k < ModelInput::named_sections().size(); ++k)
      for (const auto &name : names[k])
        {
          prm.enter_subsection(ModelInput::named_sections()[k].second + " " + name);
          declarers[k](prm);
          prm.leave_subsection();
        }
  }

  void
  ModelComponents::parse(const ModelInput &input)
  {
    bodies              = parse_list<BodyParameters>(input, "Bodies");
    amplitudes          = parse_list<AmplitudeParameters>(input, "Amplitudes");
    boundary_conditions = parse_list<BoundaryConditionParameters>(input, "Boundary conditions");
    loads               = parse_list<LoadParameters>(input, "Loads");
    probes              = parse_list<ProbeParameters>(input, "Probes");
    stations            = parse_list<StationParameters>(input, "Stations");
    joints              = parse_list<JointParameters>(input, "Joints");
  }

  std::vector<std::string>
  ModelComponents::probe_names() const
  {
    std::vector<std::string> names;
    for (const auto &p : probes)
      names.push_back(p.name);
    return names;
  }
} // namespace flexmbd
