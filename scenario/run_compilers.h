// The compiler of each run kind: a validated scenario to the engine's run config of its
// kind (the *_convert.h functions behind one signature), named in the kind's row of
// scenario/run_kinds.h. InvalidArgument naming the field when the scenario cannot be
// compiled (a refusal validation should have made: the converters check what they map).
#pragma once

#include "scenario/asset_policy.h"
#include "sorter/v1/scenario.pb.h"
#include "storage/status.h"

namespace sorter::scenario {

// Forward-declared so that the run-kind table (included across the server) pulls in no
// engine header; the converters fill its `config` (scenario/compile.h).
struct CompiledScenario;

using RunCompiler = Status (*)(const v1::Scenario& scenario, const AssetPolicy& assets, CompiledScenario* out);

Status CompileAdjustmentRun(const v1::Scenario& scenario, const AssetPolicy& assets, CompiledScenario* out);
Status CompileTransportRun(const v1::Scenario& scenario, const AssetPolicy& assets, CompiledScenario* out);
Status CompileSceneRun(const v1::Scenario& scenario, const AssetPolicy& assets, CompiledScenario* out);
Status CompileSortingRun(const v1::Scenario& scenario, const AssetPolicy& assets, CompiledScenario* out);
Status CompileStaticReposeRun(const v1::Scenario& scenario, const AssetPolicy& assets, CompiledScenario* out);
Status CompileRotatingDrumRun(const v1::Scenario& scenario, const AssetPolicy& assets, CompiledScenario* out);
Status CompilePlateImpactRun(const v1::Scenario& scenario, const AssetPolicy& assets, CompiledScenario* out);
Status CompileCalibrationRun(const v1::Scenario& scenario, const AssetPolicy& assets, CompiledScenario* out);
Status CompileConvergenceRun(const v1::Scenario& scenario, const AssetPolicy& assets, CompiledScenario* out);

}  // namespace sorter::scenario
