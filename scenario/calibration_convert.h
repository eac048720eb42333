// sorter.v1.Scenario (run kinds static_repose, rotating_drum, plate_impact, calibration)
// <-> the engine's calibration configs (engine/dem/calibration/). Absent optional fields
// take the engine structs' defaults, so the engine stays the single source of default
// values; the reverse direction spells every default out for the result file.
//
// The scenario is assumed validated (server/calibration_validation.h); what cannot be
// mapped at all (wrong run kind, an unknown clump library) is refused again with a
// message naming the field. threads = 0 stays 0 (the caller picks the worker's cores).
#pragma once

#include <string>

#include "engine/dem/calibration/calibration_run.h"
#include "sorter/v1/scenario.pb.h"

namespace sorter::scenario {

bool ToStaticReposeConfig(const v1::Scenario& scenario, engine::dem::StaticReposeConfig* out, std::string* error);
bool ToRotatingDrumConfig(const v1::Scenario& scenario, engine::dem::RotatingDrumConfig* out, std::string* error);
bool ToPlateImpactConfig(const v1::Scenario& scenario, engine::dem::PlateImpactConfig* out, std::string* error);

// The calibration: the three experiments (each with the run's material and DEM settings)
// and the fit. Empty stage lists = SeedCalibrationConfig(material code, drum wall code).
struct CalibrationJobConfig {
  engine::dem::StaticReposeConfig static_repose;
  engine::dem::RotatingDrumConfig rotating_drum;
  engine::dem::PlateImpactConfig plate_impact;
  engine::dem::CalibrationConfig calibration;
};
bool ToCalibrationJobConfig(const v1::Scenario& scenario, CalibrationJobConfig* out, std::string* error);

// The scenarios that describe the configs completely (every default spelled out).
// `original` supplies what the config does not carry (name, description, the material's
// library name).
v1::Scenario FromStaticReposeConfig(const engine::dem::StaticReposeConfig& config, const v1::Scenario& original);
v1::Scenario FromRotatingDrumConfig(const engine::dem::RotatingDrumConfig& config, const v1::Scenario& original);
v1::Scenario FromPlateImpactConfig(const engine::dem::PlateImpactConfig& config, const v1::Scenario& original);
v1::Scenario FromCalibrationJobConfig(const CalibrationJobConfig& config, const v1::Scenario& original);

}  // namespace sorter::scenario
