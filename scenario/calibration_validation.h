// Validation of the calibration run kinds (calibration.proto): static_repose,
// rotating_drum, plate_impact and calibration. Every field's range, named by path; the
// drum's speeds against the centrifuging speed of its effective radius and gravity; the
// pair table against the contacts each experiment has.
#pragma once

#include <string>

#include "scenario/validation_checker.h"
#include "sorter/v1/scenario.pb.h"

namespace sorter::scenario {

inline constexpr int kMaxCalibrationSeeds = 100;
inline constexpr int kMaxDrumSpeeds = 50;
inline constexpr int kMaxFitsPerStage = 3;

// One of the four kinds above: their material is their own CalibrationMaterial, so the
// scenario's `materials` list is not required.
bool IsCalibrationKind(const v1::Scenario& scenario);

// `path` is the path of the run, e.g. "spec.scenario.static_repose".
void CheckStaticReposeRun(Checker& c, const std::string& path, const v1::StaticReposeRun& run,
                          const v1::Scenario& scenario);
void CheckRotatingDrumRun(Checker& c, const std::string& path, const v1::RotatingDrumRun& run,
                          const v1::Scenario& scenario);
void CheckPlateImpactRun(Checker& c, const std::string& path, const v1::PlateImpactRun& run,
                         const v1::Scenario& scenario);
void CheckCalibrationRun(Checker& c, const std::string& path, const v1::CalibrationRun& run,
                         const v1::Scenario& scenario);

}  // namespace sorter::scenario
