// The calibration's configuration: the seed's stages, their validation and the drum's
// critical speed, apart from the experiments' runs (calibration_run.cc, rotating_drum.cc)
// so that the scenario compiler, and through it the server, links these without the DEM.
#include <cmath>
#include <numbers>

#include "engine/core/format.h"
#include "engine/dem/calibration/calibration_run.h"
#include "engine/dem/calibration/rotating_drum.h"

namespace sorter::engine::dem {

double CriticalDrumSpeedRpm(double radius, double gravity) {
  return 60.0 * std::sqrt(gravity / radius) / (2.0 * std::numbers::pi);
}

CalibrationConfig SeedCalibrationConfig(const std::string& p, const std::string& w) {
  CalibrationConfig c;
  c.static_repose = {{{p, p, PairField::kSlidingFriction}, 0.05, 1.0, 0.5},
                     {{p, p, PairField::kRollingFriction}, 0.0, 0.1, 0.01}};
  c.drum = {{{p, w, PairField::kSlidingFriction}, 0.05, 1.0, 0.3},
            {{p, w, PairField::kRollingFriction}, 0.0, 0.05, 5e-3}};
  c.plate = {{{p, p, PairField::kRestitution}, 0.05, 0.9, 0.3}, {{p, w, PairField::kRestitution}, 0.05, 0.9, 0.2}};
  return c;
}

EngineError ValidateCalibration(const CalibrationConfig& c, size_t expected_drum_speeds) {
  auto check = [&](const std::vector<ParameterFit>& fits, const std::string& stage) -> EngineError {
    for (const ParameterFit& f : fits) {
      const std::string field = "calibration." + stage;
      if (EngineError e = ValidateRange({f.parameter, f.lo, f.hi, 2}, field); !e.ok()) return e;
      if (!(f.initial >= f.lo && f.initial <= f.hi))
        return EngineError::Invalid(Format("%s (%s, %s).%s.initial: %g is outside [%g, %g]", field.c_str(),
                                           f.parameter.a.c_str(), f.parameter.b.c_str(),
                                           PairFieldName(f.parameter.field), f.initial, f.lo, f.hi));
      MaterialPairValues unused;
      if (EngineError e = c.start.Lookup(f.parameter.a, f.parameter.b, &unused); !e.ok())
        return EngineError::Invalid(field + ": " + e.message);
    }
    return EngineError::Ok();
  };
  if (EngineError e = check(c.static_repose, "static_repose"); !e.ok()) return e;
  if (EngineError e = check(c.drum, "rotating_drum"); !e.ok()) return e;
  if (EngineError e = check(c.plate, "plate_impact"); !e.ok()) return e;
  if (c.targets.drum_angles_deg.size() != expected_drum_speeds ||
      c.uncertainties.drum_angles_deg.size() != expected_drum_speeds)
    return EngineError::Invalid(Format("calibration.targets.drum_angles_deg: need one target and uncertainty per drum "
                                       "speed (%zu)",
                                       expected_drum_speeds));
  bool positive = c.uncertainties.static_angle_deg > 0.0 && c.uncertainties.plate_fractions[0] > 0.0 &&
                  c.uncertainties.plate_fractions[1] > 0.0;
  for (double u : c.uncertainties.drum_angles_deg) positive = positive && u > 0.0;
  if (!positive) return EngineError::Invalid("calibration.uncertainties: every uncertainty must be > 0");
  if (c.search.max_evaluations < 3) return EngineError::Invalid("calibration.search.max_evaluations: must be >= 3");
  if (c.search.start_grid < 0 || c.search.start_grid == 1 || c.search.start_grid > 11)
    return EngineError::Invalid("calibration.search.start_grid: must be 0 (off) or in [2, 11]");
  for (const auto* stage : {&c.static_repose, &c.drum, &c.plate}) {
    if (stage->empty() || c.search.start_grid == 0) continue;
    const double grid = std::pow(c.search.start_grid, static_cast<double>(stage->size()));
    if (grid + static_cast<double>(stage->size()) + 1.0 > c.search.max_evaluations) {
      return EngineError::Invalid(Format(
          "calibration.search.start_grid: %d points per parameter make %.0f grid points for a stage of %zu "
          "parameters, leaving no room for the search within max_evaluations = %d",
          c.search.start_grid, grid, stage->size(), c.search.max_evaluations));
    }
  }
  if (!(c.search.initial_step > 0.0 && c.search.initial_step <= 1.0))
    return EngineError::Invalid("calibration.search.initial_step: must be in (0, 1]");
  return EngineError::Ok();
}

}  // namespace sorter::engine::dem
