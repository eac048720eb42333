#include "engine/dem/calibration/calibration_run.h"
#include "engine/core/format.h"

#include <algorithm>
#include <cstdio>
#include <functional>

namespace sorter::engine::dem {
namespace {

double Residual2(double measured, double target, double uncertainty) {
  const double r = (measured - target) / uncertainty;
  return r * r;
}

double StaticMisfit(double angle, const CalibrationConfig& c) {
  return Residual2(angle, c.targets.static_angle_deg, c.uncertainties.static_angle_deg);
}

double DrumMisfit(const std::vector<double>& angles, const CalibrationConfig& c) {
  double sum = 0.0;
  for (size_t k = 0; k < angles.size(); ++k)
    sum += Residual2(angles[k], c.targets.drum_angles_deg[k], c.uncertainties.drum_angles_deg[k]);
  return sum / static_cast<double>(angles.size());
}

double PlateMisfit(const std::array<double, 2>& m, const CalibrationConfig& c) {
  return 0.5 * (Residual2(m[0], c.targets.plate_fractions[0], c.uncertainties.plate_fractions[0]) +
                Residual2(m[1], c.targets.plate_fractions[1], c.uncertainties.plate_fractions[1]));
}

EngineError Apply(const std::vector<ParameterFit>& fits, const std::vector<double>& x, MaterialPairTable* table) {
  for (size_t i = 0; i < fits.size(); ++i) {
    if (EngineError e = SetPairParameter(fits[i].parameter, x[i], table); !e.ok()) return e;
  }
  return EngineError::Ok();
}

// One stage: Nelder-Mead over the stage's parameters; `measure` maps a table to a misfit.
// An experiment's error stops the search and is returned.
EngineError FitStage(const std::string& name, const std::vector<ParameterFit>& fits, const NelderMeadOptions& search,
                     const std::function<EngineError(const MaterialPairTable&, double*)>& measure,
                     MaterialPairTable* table, CalibrationStageResult* out) {
  out->stage = name;
  if (fits.empty()) return EngineError::Ok();
  std::vector<double> x0, lo, hi;
  for (const ParameterFit& f : fits) {
    x0.push_back(f.initial);
    lo.push_back(f.lo);
    hi.push_back(f.hi);
  }
  EngineError failure = EngineError::Ok();
  auto objective = [&](const std::vector<double>& x) {
    if (!failure.ok()) return 1e300;
    MaterialPairTable trial = *table;
    double misfit = 1e300;
    if (EngineError e = Apply(fits, x, &trial); !e.ok()) {
      failure = e;
    } else if (EngineError e2 = measure(trial, &misfit); !e2.ok()) {
      failure = e2;
    }
    return misfit;
  };
  const NelderMeadResult r = MinimiseNelderMead(objective, x0, lo, hi, search);
  if (!failure.ok()) return failure;
  out->fitted = r.x;
  out->misfit = r.value;
  out->evaluations = r.evaluations - r.repeated;  // experiment runs; a revisited point costs none
  out->converged = r.converged;
  return Apply(fits, r.x, table);
}

struct Quantity {
  std::string name;
  double value;
};

EngineError MeasureAll(CalibrationExperiments& ex, const MaterialPairTable& t, std::vector<Quantity>* out) {
  out->clear();
  double angle = 0.0;
  if (EngineError e = ex.StaticAngle(t, &angle); !e.ok()) return e;
  out->push_back({"static_angle_deg", angle});
  std::vector<double> drum;
  if (EngineError e = ex.DrumAngles(t, &drum); !e.ok()) return e;
  for (size_t k = 0; k < drum.size(); ++k) out->push_back({Format("drum_angle_deg[%zu]", k), drum[k]});
  std::array<double, 2> plate{};
  if (EngineError e = ex.PlateFractions(t, &plate); !e.ok()) return e;
  out->push_back({"plate_m1", plate[0]});
  out->push_back({"plate_m2", plate[1]});
  return EngineError::Ok();
}

}  // namespace

DemCalibrationExperiments::DemCalibrationExperiments(StaticReposeConfig static_repose, RotatingDrumConfig drum,
                                                     PlateImpactConfig plate, RunObserver& observer)
    : static_repose_(std::move(static_repose)), drum_(std::move(drum)), plate_(std::move(plate)), observer_(observer) {}

EngineError DemCalibrationExperiments::StaticAngle(const MaterialPairTable& pairs, double* angle_deg) {
  static_repose_.dem.pairs = pairs;
  StaticReposeResult r;
  if (EngineError e = RunStaticRepose(static_repose_, observer_, &r); !e.ok()) return e;
  *angle_deg = r.mean_angle_deg;
  return EngineError::Ok();
}

EngineError DemCalibrationExperiments::DrumAngles(const MaterialPairTable& pairs, std::vector<double>* angles_deg) {
  drum_.dem.pairs = pairs;
  RotatingDrumResult r;
  if (EngineError e = RunRotatingDrum(drum_, observer_, &r); !e.ok()) return e;
  angles_deg->clear();
  for (const RotatingDrumSpeed& s : r.speeds) angles_deg->push_back(s.mean_angle_deg);
  return EngineError::Ok();
}

EngineError DemCalibrationExperiments::PlateFractions(const MaterialPairTable& pairs,
                                                      std::array<double, 2>* fractions) {
  plate_.dem.pairs = pairs;
  PlateImpactResult r;
  if (EngineError e = RunPlateImpact(plate_, observer_, &r); !e.ok()) return e;
  *fractions = {r.mean_fractions[0], r.mean_fractions[1]};
  return EngineError::Ok();
}

EngineError RunCalibration(const CalibrationConfig& c, CalibrationExperiments& ex, size_t drum_speeds,
                           CalibrationResult* out) {
  *out = CalibrationResult{};
  if (EngineError e = ValidateCalibration(c, drum_speeds); !e.ok()) return e;
  MaterialPairTable table = c.start;
  // Stages 1-3 each start from the table the stages before them left.
  auto static_misfit = [&](const MaterialPairTable& t, double* m) {
    double angle = 0.0;
    if (EngineError e = ex.StaticAngle(t, &angle); !e.ok()) return e;
    *m = StaticMisfit(angle, c);
    return EngineError::Ok();
  };
  auto drum_misfit = [&](const MaterialPairTable& t, double* m) {
    std::vector<double> angles;
    if (EngineError e = ex.DrumAngles(t, &angles); !e.ok()) return e;
    if (angles.size() != drum_speeds) return EngineError::Invalid("calibration: the drum returned a wrong count");
    *m = DrumMisfit(angles, c);
    return EngineError::Ok();
  };
  auto plate_misfit = [&](const MaterialPairTable& t, double* m) {
    std::array<double, 2> f{};
    if (EngineError e = ex.PlateFractions(t, &f); !e.ok()) return e;
    *m = PlateMisfit(f, c);
    return EngineError::Ok();
  };
  CalibrationStageResult s1, s2, s3;
  if (EngineError e = FitStage("static_repose", c.static_repose, c.search, static_misfit, &table, &s1); !e.ok())
    return e;
  if (EngineError e = FitStage("rotating_drum", c.drum, c.search, drum_misfit, &table, &s2); !e.ok()) return e;
  if (EngineError e = FitStage("plate_impact", c.plate, c.search, plate_misfit, &table, &s3); !e.ok()) return e;
  out->stages = {s1, s2, s3};

  // Stage 4: the angles again, now with the CORs of stage 3.
  if (EngineError e = ex.StaticAngle(table, &out->verification.static_angle_deg); !e.ok()) return e;
  if (EngineError e = ex.DrumAngles(table, &out->verification.drum_angles_deg); !e.ok()) return e;
  out->verification.plate_fractions = {};
  const double n = 1.0 + static_cast<double>(drum_speeds);
  out->verification_misfit = (StaticMisfit(out->verification.static_angle_deg, c) +
                              DrumMisfit(out->verification.drum_angles_deg, c) * static_cast<double>(drum_speeds)) /
                             n;

  if (c.sensitivity) {
    std::vector<ParameterFit> all = c.static_repose;
    all.insert(all.end(), c.drum.begin(), c.drum.end());
    all.insert(all.end(), c.plate.begin(), c.plate.end());
    for (const ParameterFit& f : all) {
      MaterialPairValues v;
      if (EngineError e = table.Lookup(f.parameter.a, f.parameter.b, &v); !e.ok()) return e;
      const double x = f.parameter.field == PairField::kRestitution      ? v.restitution
                       : f.parameter.field == PairField::kSlidingFriction ? v.sliding_friction
                                                                           : v.rolling_friction;
      // Central difference over a tenth of the range, kept inside it.
      const double h = 0.05 * (f.hi - f.lo);
      const double x_lo = std::max(f.lo, x - h), x_hi = std::min(f.hi, x + h);
      std::vector<Quantity> below, above;
      MaterialPairTable t = table;
      if (EngineError e = SetPairParameter(f.parameter, x_lo, &t); !e.ok()) return e;
      if (EngineError e = MeasureAll(ex, t, &below); !e.ok()) return e;
      if (EngineError e = SetPairParameter(f.parameter, x_hi, &t); !e.ok()) return e;
      if (EngineError e = MeasureAll(ex, t, &above); !e.ok()) return e;
      for (size_t q = 0; q < below.size(); ++q) {
        SensitivityRow row;
        row.quantity = below[q].name;
        row.parameter = f.parameter;
        row.derivative = (above[q].value - below[q].value) / (x_hi - x_lo);
        row.over_range = row.derivative * (f.hi - f.lo);
        out->sensitivity.push_back(row);
      }
    }
  }
  out->fitted = table;
  return EngineError::Ok();
}

}  // namespace sorter::engine::dem
