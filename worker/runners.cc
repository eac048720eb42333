#include "worker/runners.h"

#include <cstring>

#include "worker/run_calibration.h"
#include "worker/run_common.h"
#include "worker/run_convergence.h"

namespace sorter::worker {
namespace {

struct RunnerRow {
  const char* kind;  // RunKind::name
  Runner run;
};

constexpr RunnerRow kRunners[] = {
    {"adjustment", &RunAdjustmentJob},       {"transport", &RunTransportJob},
    {"scene", &RunSceneJob},                 {"sorting", &RunSortingJob},
    {"static_repose", &RunStaticReposeJob},  {"rotating_drum", &RunRotatingDrumJob},
    {"plate_impact", &RunPlateImpactJob},    {"calibration", &RunCalibrationJob},
    {"convergence", &RunConvergenceJob},
};

}  // namespace

Runner FindRunner(const scenario::RunKind& kind) {
  for (const RunnerRow& r : kRunners) {
    if (std::strcmp(r.kind, kind.name) == 0) return r.run;
  }
  return nullptr;
}

}  // namespace sorter::worker
