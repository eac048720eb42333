// The calibration run (seed Appendix A): contact parameters fitted to measured values of
// the three experiments, stage by stage in the seed's order:
//   1. static repose  -> particle-particle sliding and rolling friction
//   2. rotating drum  -> particle-wall sliding and rolling friction (stage 1's values kept)
//   3. plate impact   -> coefficients of restitution (particle-particle, particle-wall)
//   4. verification   -> stages 1 and 2 rerun with every fitted value
// Each stage minimises the mean squared normalised residual
//   misfit = (1/K) sum_k ((measured_k - target_k) / uncertainty_k)^2
// over its parameters with Nelder-Mead on their ranges (nelder_mead.h), from the seed's
// initial values; a misfit of 1 means "within the lab's spread on average". The fitted
// table is the start table with the fitted entries replaced: Tab. 1's form, ready for a
// sorting scenario.
//
// Identifiability: stage 1 fits two parameters to one angle, so it has a line of exact
// solutions (a rougher pile can come from more sliding or more rolling friction); the fit
// returns the point on it that Nelder-Mead reaches from the initial values, and the
// sensitivity rows show which combination the angle fixes. Recovering Tab. 1's pair from
// the angle alone needs a second measurement (the seed resolves it with stage 4 and by
// judgement). The drum (three speeds) and the plate (two boxes) have as many measured
// values as parameters.
//
// The experiments sit behind an interface, so the driver is tested with a model whose
// answer is known and runs the DEM experiments in production.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "engine/core/engine_error.h"
#include "engine/core/run_observer.h"
#include "engine/dem/calibration/nelder_mead.h"
#include "engine/dem/calibration/parameter_range.h"
#include "engine/dem/calibration/plate_impact.h"
#include "engine/dem/calibration/rotating_drum.h"
#include "engine/dem/calibration/static_repose.h"

namespace sorter::engine::dem {

// What the experiments measure (or a lab measured).
struct CalibrationMeasurements {
  double static_angle_deg = 0.0;
  std::vector<double> drum_angles_deg;        // one per drum speed
  std::array<double, 2> plate_fractions{};    // m1, m2 (seed: m3 is too small to fit)
};

class CalibrationExperiments {
 public:
  virtual ~CalibrationExperiments() = default;
  virtual EngineError StaticAngle(const MaterialPairTable& pairs, double* angle_deg) = 0;
  virtual EngineError DrumAngles(const MaterialPairTable& pairs, std::vector<double>* angles_deg) = 0;
  virtual EngineError PlateFractions(const MaterialPairTable& pairs, std::array<double, 2>* fractions) = 0;
};

// The DEM experiments; each call replaces the config's pair table with `pairs` and
// returns the mean over the config's seeds.
class DemCalibrationExperiments : public CalibrationExperiments {
 public:
  DemCalibrationExperiments(StaticReposeConfig static_repose, RotatingDrumConfig drum, PlateImpactConfig plate,
                            RunObserver& observer);
  EngineError StaticAngle(const MaterialPairTable& pairs, double* angle_deg) override;
  EngineError DrumAngles(const MaterialPairTable& pairs, std::vector<double>* angles_deg) override;
  EngineError PlateFractions(const MaterialPairTable& pairs, std::array<double, 2>* fractions) override;

 private:
  StaticReposeConfig static_repose_;
  RotatingDrumConfig drum_;
  PlateImpactConfig plate_;
  RunObserver& observer_;
};

struct ParameterFit {
  PairParameter parameter;
  double lo = 0.0, hi = 0.0;  // the search range, lo < hi
  double initial = 0.0;       // in [lo, hi]
};

struct CalibrationConfig {
  MaterialPairTable start = SeedMaterialPairTable();  // entries not fitted stay as here
  CalibrationMeasurements targets;
  CalibrationMeasurements uncertainties;  // one standard deviation each, > 0
  std::vector<ParameterFit> static_repose;  // stage 1
  std::vector<ParameterFit> drum;           // stage 2
  std::vector<ParameterFit> plate;          // stage 3
  NelderMeadOptions search;
  bool sensitivity = false;  // central differences of every measurement at the fitted point
};

// The seed's stages and initial values (Appendix A) for particle code `p` and wall code
// `w`: pp friction 0.5 in [0.05, 1], pp rolling 0.01 in [0, 0.1]; pw friction 0.3 in
// [0.05, 1], pw rolling 5e-3 in [0, 0.05]; COR pp 0.3 and pw 0.2, both in [0.05, 0.9]
// (the ranges are our choice).
CalibrationConfig SeedCalibrationConfig(const std::string& p, const std::string& w);

struct CalibrationStageResult {
  std::string stage;               // "static_repose", "rotating_drum", "plate_impact"
  std::vector<double> fitted;      // one per ParameterFit of the stage
  double misfit = 0.0;             // at the fitted point
  int evaluations = 0;             // experiment runs (a point the search revisits is not rerun)
  bool converged = false;
};

// How much a parameter moves a measured value at the fitted point.
struct SensitivityRow {
  std::string quantity;      // "static_angle_deg", "drum_angle_deg[1]", "plate_m1", ...
  PairParameter parameter;
  double derivative = 0.0;   // d quantity / d parameter
  double over_range = 0.0;   // derivative * (hi - lo): the change across the search range
};

struct CalibrationResult {
  MaterialPairTable fitted;
  std::vector<CalibrationStageResult> stages;
  CalibrationMeasurements verification;  // stages 1 and 2 rerun with the fitted table
  double verification_misfit = 0.0;      // over the static angle and the drum angles
  std::vector<SensitivityRow> sensitivity;
};

// InvalidConfig naming the field: an empty range (hi <= lo), an initial value outside its
// range, a parameter whose pair is missing from the start table, an uncertainty <= 0,
// drum targets not matching `expected_drum_speeds`.
EngineError ValidateCalibration(const CalibrationConfig& config, size_t expected_drum_speeds);
EngineError RunCalibration(const CalibrationConfig& config, CalibrationExperiments& experiments,
                           size_t drum_speeds, CalibrationResult* out);

}  // namespace sorter::engine::dem
