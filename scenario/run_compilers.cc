#include "scenario/run_compilers.h"

#include <string>

#include "scenario/calibration_convert.h"
#include "scenario/compile.h"
#include "scenario/convergence_convert.h"
#include "scenario/scenario_convert.h"
#include "scenario/scene_convert.h"
#include "scenario/sorting_convert.h"
#include "scenario/transport_convert.h"

namespace sorter::scenario {
namespace {

// A converter that reads no file.
template <typename Config, bool (*kConvert)(const v1::Scenario&, Config*, std::string*)>
Status Convert(const v1::Scenario& scenario, CompiledScenario* out) {
  Config config;
  std::string error;
  if (!kConvert(scenario, &config, &error)) return Status::InvalidArgument(error);
  out->config = std::move(config);
  return Status::Ok();
}

// A converter that may read the meshes and fields the policy allows.
template <typename Config, bool (*kConvert)(const v1::Scenario&, Config*, std::string*, const AssetPolicy&)>
Status ConvertWithAssets(const v1::Scenario& scenario, const AssetPolicy& assets, CompiledScenario* out) {
  Config config;
  std::string error;
  if (!kConvert(scenario, &config, &error, assets)) return Status::InvalidArgument(error);
  out->config = std::move(config);
  return Status::Ok();
}

}  // namespace

Status CompileAdjustmentRun(const v1::Scenario& s, const AssetPolicy&, CompiledScenario* out) {
  return Convert<engine::AdjustmentStudyConfig, &ToAdjustmentStudyConfig>(s, out);
}
Status CompileTransportRun(const v1::Scenario& s, const AssetPolicy&, CompiledScenario* out) {
  return Convert<engine::dem::TransportStudyConfig, &ToTransportStudyConfig>(s, out);
}
Status CompileSceneRun(const v1::Scenario& s, const AssetPolicy& assets, CompiledScenario* out) {
  return ConvertWithAssets<engine::dem::SceneRunConfig, &ToSceneRunConfig>(s, assets, out);
}
Status CompileSortingRun(const v1::Scenario& s, const AssetPolicy& assets, CompiledScenario* out) {
  return ConvertWithAssets<engine::sorting::SortingRunConfig, &ToSortingRunConfig>(s, assets, out);
}
Status CompileStaticReposeRun(const v1::Scenario& s, const AssetPolicy&, CompiledScenario* out) {
  return Convert<engine::dem::StaticReposeConfig, &ToStaticReposeConfig>(s, out);
}
Status CompileRotatingDrumRun(const v1::Scenario& s, const AssetPolicy&, CompiledScenario* out) {
  return Convert<engine::dem::RotatingDrumConfig, &ToRotatingDrumConfig>(s, out);
}
Status CompilePlateImpactRun(const v1::Scenario& s, const AssetPolicy&, CompiledScenario* out) {
  return Convert<engine::dem::PlateImpactConfig, &ToPlateImpactConfig>(s, out);
}
Status CompileCalibrationRun(const v1::Scenario& s, const AssetPolicy&, CompiledScenario* out) {
  return Convert<CalibrationJobConfig, &ToCalibrationJobConfig>(s, out);
}
Status CompileConvergenceRun(const v1::Scenario& s, const AssetPolicy&, CompiledScenario* out) {
  return Convert<engine::convergence::ConvergenceConfig, &ToConvergenceConfig>(s, out);
}

}  // namespace sorter::scenario
