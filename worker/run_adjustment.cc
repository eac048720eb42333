// The adjustment run kind (PHYSICS.md §6) as a worker job.
#include "engine/adjust/adjustment_study.h"
#include "worker/result_convert.h"
#include "worker/run_common.h"
#include "scenario/scenario_convert.h"

namespace sorter::worker {
// The scenario compiler's names (scenario/): validation, compilation, sweeps, run kinds.
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)

Status RunAdjustmentJob(RunConfig& compiled, const v1::Scenario& scenario, const RunRequest& request, engine::RunObserver& observer,
                        v1::Results* results) {
  engine::AdjustmentStudyConfig config = std::get<engine::AdjustmentStudyConfig>(std::move(compiled));
  if (config.threads == 0) config.threads = request.threads;

  engine::AdjustmentStudyResult study;
  if (Status s = ToStatus(engine::RunAdjustmentStudy(config, observer, &study)); !s.ok()) return s;

  v1::Results out;
  *out.mutable_adjustment() = ToAdjustmentResult(study);
  FillProvenance(config.seed, study.threads, study.wall_time_seconds, out.mutable_provenance());
  FillJetProvenance(config.jet, "", out.mutable_provenance());
  // The file records the effective scenario: every default the run used is spelled out.
  if (Status s = WriteRunResults(request, "adjustment", FromAdjustmentStudyConfig(config, scenario), &out); !s.ok()) {
    return s;
  }
  *results = std::move(out);
  return Status::Ok();
}

}  // namespace sorter::worker
