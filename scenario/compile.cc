#include "scenario/compile.h"

#include "scenario/scenario_validation.h"

namespace sorter::scenario {
namespace {

// Steps 2 and 3 of a scenario that passed validation. A converter's refusal (a gap in
// validation) is reported under the scenario's path, as every refusal names a field.
Status CompileValidated(const v1::Scenario& scenario, const std::string& path, const AssetPolicy& assets,
                        CompiledScenario* out) {
  out->kind = FindRunKind(scenario.run_case());
  if (out->kind == nullptr) return Status::InvalidArgument("spec.scenario.run: required");
  if (out->kind->compile == nullptr) {  // a sweep: priced over its points, run by them
    out->config = std::monostate{};
    return EstimateJobCost(scenario, &out->cost);
  }
  if (Status s = out->kind->compile(scenario, assets, out); !s.ok()) {
    return Status::InvalidArgument(path + ": " + s.message());
  }
  out->cost = CostOfRun(out->config);
  return Status::Ok();
}

}  // namespace

Status CompileScenario(const v1::Scenario& scenario, const CompileOptions& options, CompiledScenario* out) {
  if (Status s = ValidateScenario(scenario, options.path, options.assets); !s.ok()) return s;
  return CompileValidated(scenario, options.path, options.assets, out);
}

Status CompileCreateJobRequest(const v1::CreateJobRequest& request, const AssetPolicy& assets,
                               CompiledScenario* out) {
  if (Status s = ValidateCreateJobRequest(request, assets); !s.ok()) return s;
  AssetPolicy no_reads = assets;
  no_reads.load = false;
  return CompileValidated(request.spec().scenario(), "spec.scenario", no_reads, out);
}

}  // namespace sorter::scenario
