#include <flexmbd/app/analysis_registry.h>
#include <flexmbd/app/frequency_analysis.h>
#include <flexmbd/app/multibody_analysis.h>
#include <flexmbd/app/reduction_analysis.h>
#include <flexmbd/app/transient_analysis.h>
#include <flexmbd/base/input_error.h>
#include <flexmbd/base/root_process.h>

namespace flexmbd
{
  namespace
  {
    /** One registration line per analysis. */
    template <typename AnalysisClass>
    AnalysisType
    registration(const std::string &name, const std::string &description)
    {
      return {name,
              description,
              &AnalysisClass::declare_parameters,
              [](const ModelInput &input, std::ostream &out) -> std::unique_ptr<Analysis> {
                return std::make_unique<AnalysisClass>(input, out);
              }};
    }
  } // namespace

  const std::vector<AnalysisType> &
  analysis_types()
  {
    static const std::vector<AnalysisType> types = {
        registration<TransientAnalysis>(
            "Transient",
            "the FE model over time: Time integration/Scheme = HHT, Newmark, Static (load "
            "stepping) or Central difference (explicit, subsection Explicit)"),
        registration<FrequencyAnalysis>(
            "Frequency",
            "eigenfrequencies and mode shapes of the FE model linearized at t = 0, joints and "
            "supports included (subsection Frequency)"),
        registration<ReductionAnalysis>(
            "Reduction",
            "Craig-Bampton reduction of one body to a reduced-model file (subsection "
            "Reduction)"),
        registration<MultibodyAnalysis>(
            "Multibody",
            "the model as rigid and reduced (floating-frame) bodies with the joints as "
            "constraints: Time integration/Scheme = HHT or BDF (SUNDIALS IDA, subsection "
            "Multibody)")};
    return types;
  }

  std::unique_ptr<Analysis>
  create_analysis(const ModelInput &input, std::ostream &out)
  {
    const std::string name = input.get("Analysis");
    // The reductions and the multibody solver are small and serial (doc/parallel.md).
    check_input(name == "Transient" || !is_distributed(MPI_COMM_WORLD),
                input.file() + ": Analysis: a " + name +
                    " analysis runs on one MPI rank; only Transient runs are distributed (run "
                    "it without mpirun, or with -np 1)");
    for (const auto &type : analysis_types())
      if (type.name == name)
        return type.create(input, out);
    throw InputError(input.file() + ": Analysis: unknown analysis '" + name + "'");
  }
} // namespace flexmbd
