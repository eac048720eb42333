// Calibration experiment results (engine) -> their sorter.v1 messages (calibration.proto):
// the rows keep the engine's order (runs by seed; drum points speed-major, then seed);
// each result's one-row summary holds what a lab reports (mean and spread).
#pragma once

#include "engine/dem/calibration/calibration_run.h"
#include "sorter/v1/calibration.pb.h"

namespace sorter::worker {

v1::StaticReposeResult ToStaticReposeResult(const engine::dem::StaticReposeResult& result);
v1::RotatingDrumResult ToRotatingDrumResult(const engine::dem::RotatingDrumResult& result, double radius);
v1::PlateImpactResult ToPlateImpactResult(const engine::dem::PlateImpactResult& result);

// `config` supplies the stages' parameters and ranges, the targets and the start table.
v1::CalibrationResult ToCalibrationResult(const engine::dem::CalibrationResult& result,
                                          const engine::dem::CalibrationConfig& config);

}  // namespace sorter::worker
