// The one place where the public scenario (sorter.v1.Scenario) meets the engine's plain
// config structs. Absent optional fields take the engine's defaults, so the engine's
// config is the single source of default values. Both directions exist so that the
// effective scenario (every default filled in) can be written into the result file and
// so that the mapping is testable as a round trip.
//
// The scenario is assumed validated (server/scenario_validation.h); the engine checks its
// own preconditions again.
#pragma once

#include <string>

#include "engine/adjust/adjustment_study.h"
#include "sorter/v1/scenario.pb.h"

namespace sorter::scenario {

// Returns false with *error set when the scenario's run kind is not an adjustment run.
bool ToAdjustmentStudyConfig(const v1::Scenario& scenario, engine::AdjustmentStudyConfig* out, std::string* error);

// The representative pairing of an AdjustmentRun or AdjustmentRunRef (UNSPECIFIED = envelope).
engine::RepresentativePairing ToPairing(v1::RepresentativePairing pairing);
v1::RepresentativePairing FromPairing(engine::RepresentativePairing pairing);

// The scenario that describes `config` completely (all optional fields present).
// The jet as the scenario spells it (its source named; the exit velocity only when given).
void SetAnalyticTwinJet(const engine::TwinJetConfig& jet, v1::AnalyticTwinJet* out);

v1::Scenario FromAdjustmentStudyConfig(const engine::AdjustmentStudyConfig& config, const v1::Scenario& original);


}  // namespace sorter::scenario
