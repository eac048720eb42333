// Results of the calibration run kinds as text tables (`sorterctl results`), angles in
// deg, lengths in mm, mass fractions in %:
//  static_repose: "static repose runs" (seed, angle, foot [mm], bins, clumps, lost, wall [s])
//    and "static repose: <mean> +- <std> deg over N runs";
//  rotating_drum: "rotating drum points" (rpm, seed, angle +- time spread, centroid angle,
//    samples, clumps, lost, wall [s]), "rotating drum speeds" (rpm, mean, std, centroid,
//    Froude number) and the critical speed;
//  plate_impact: "plate impact runs" (seed, m1, m2, m3, missed, remaining [%], clumps,
//    end [s], wall [s]) and the mean +- std row;
//  calibration: "fitted pair table" (Tab. 1's form, fitted pairs marked '*'), "stages"
//    (parameters, fitted values, misfit, evaluations, converged), "verification"
//    (quantity, target +- uncertainty, value, residual) and, if computed, "sensitivity".
#pragma once

#include <string>

#include "sorter/v1/results.pb.h"

namespace sorter::cli {

std::string FormatStaticReposeTables(const v1::StaticReposeResult& result);
std::string FormatRotatingDrumTables(const v1::RotatingDrumResult& result);
std::string FormatPlateImpactTables(const v1::PlateImpactResult& result);
std::string FormatCalibrationTables(const v1::CalibrationResult& result);

}  // namespace sorter::cli
