#include "worker/calibration_result_convert.h"

#include <cstdio>
#include <string>
#include <vector>

namespace sorter::worker {
namespace {

namespace dem = engine::dem;

std::string ParameterName(const dem::PairParameter& p) {
  return p.a + "-" + p.b + " " + dem::PairFieldName(p.field);
}

std::string Value(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

bool SamePair(const dem::PairParameter& p, const std::string& a, const std::string& b) {
  return (p.a == a && p.b == b) || (p.a == b && p.b == a);
}

}  // namespace

v1::StaticReposeResult ToStaticReposeResult(const dem::StaticReposeResult& r) {
  v1::StaticReposeResult out;
  for (const dem::StaticReposeRun& run : r.runs) {
    v1::StaticReposeRunRow* row = out.add_runs();
    row->set_seed(run.seed);
    row->set_angle_deg(run.angle_deg);
    row->set_foot_radius(run.foot_radius);
    row->set_fit_points(run.fit_points);
    row->set_clumps(run.clumps);
    row->set_lost(run.lost);
    row->set_lift_end_time(run.lift_end_time);
    row->set_simulated_time(run.simulated_time);
    row->set_sphere_steps(run.sphere_steps);
    row->set_wall_time_seconds(run.wall_time_seconds);
    for (const dem::ProfilePoint& p : run.profile) {
      v1::StaticReposeProfileRow* point = out.add_profile();
      point->set_seed(run.seed);
      point->set_radius(p.coordinate);
      point->set_height(p.height);
    }
  }
  v1::StaticReposeSummaryRow* s = out.add_summary();
  s->set_runs(static_cast<int32_t>(r.runs.size()));
  s->set_mean_angle_deg(r.mean_angle_deg);
  s->set_std_angle_deg(r.std_angle_deg);
  return out;
}

v1::RotatingDrumResult ToRotatingDrumResult(const dem::RotatingDrumResult& r, double radius) {
  v1::RotatingDrumResult out;
  for (const dem::RotatingDrumPoint& p : r.points) {
    v1::RotatingDrumPointRow* row = out.add_points();
    row->set_speed_rpm(p.speed_rpm);
    row->set_seed(p.seed);
    row->set_angle_deg(p.angle_deg);
    row->set_angle_std_deg(p.angle_std_deg);
    row->set_centroid_angle_deg(p.centroid_angle_deg);
    row->set_samples(p.samples);
    row->set_clumps(p.clumps);
    row->set_lost(p.lost);
    row->set_sphere_steps(p.sphere_steps);
    row->set_wall_time_seconds(p.wall_time_seconds);
  }
  for (const dem::RotatingDrumSpeed& s : r.speeds) {
    v1::RotatingDrumSpeedRow* row = out.add_speeds();
    row->set_speed_rpm(s.speed_rpm);
    row->set_mean_angle_deg(s.mean_angle_deg);
    row->set_std_angle_deg(s.std_angle_deg);
    row->set_mean_centroid_angle_deg(s.mean_centroid_angle_deg);
    const double ratio = r.critical_speed_rpm > 0 ? s.speed_rpm / r.critical_speed_rpm : 0.0;
    row->set_froude_number(ratio * ratio);
  }
  v1::RotatingDrumSummaryRow* summary = out.add_summary();
  summary->set_critical_speed_rpm(r.critical_speed_rpm);
  summary->set_radius(radius);
  return out;
}

v1::PlateImpactResult ToPlateImpactResult(const dem::PlateImpactResult& r) {
  v1::PlateImpactResult out;
  for (const dem::PlateImpactRun& run : r.runs) {
    v1::PlateImpactRunRow* row = out.add_runs();
    row->set_seed(run.seed);
    row->set_m1(run.fractions[0]);
    row->set_m2(run.fractions[1]);
    row->set_m3(run.fractions[2]);
    row->set_missed_fraction(run.missed_fraction);
    row->set_remaining_fraction(run.remaining_fraction);
    row->set_clumps(run.clumps);
    row->set_end_time(run.end_time);
    row->set_sphere_steps(run.sphere_steps);
    row->set_wall_time_seconds(run.wall_time_seconds);
  }
  v1::PlateImpactSummaryRow* s = out.add_summary();
  s->set_runs(static_cast<int32_t>(r.runs.size()));
  s->set_mean_m1(r.mean_fractions[0]);
  s->set_mean_m2(r.mean_fractions[1]);
  s->set_mean_m3(r.mean_fractions[2]);
  s->set_std_m1(r.std_fractions[0]);
  s->set_std_m2(r.std_fractions[1]);
  s->set_std_m3(r.std_fractions[2]);
  return out;
}

v1::CalibrationResult ToCalibrationResult(const dem::CalibrationResult& r, const dem::CalibrationConfig& c) {
  v1::CalibrationResult out;
  const std::vector<const std::vector<dem::ParameterFit>*> stage_fits = {&c.static_repose, &c.drum, &c.plate};
  for (const engine::MaterialPairEntry& e : r.fitted.entries()) {
    v1::CalibrationPairRow* row = out.add_pairs();
    row->set_a(e.a);
    row->set_b(e.b);
    row->set_restitution(e.values.restitution);
    row->set_sliding_friction(e.values.sliding_friction);
    row->set_rolling_friction(e.values.rolling_friction);
    bool fitted = false;
    for (const auto* fits : stage_fits) {
      for (const dem::ParameterFit& f : *fits) fitted = fitted || SamePair(f.parameter, e.a, e.b);
    }
    row->set_fitted(fitted);
  }
  int evaluations = 0;
  for (size_t i = 0; i < r.stages.size() && i < stage_fits.size(); ++i) {
    const dem::CalibrationStageResult& stage = r.stages[i];
    const std::vector<dem::ParameterFit>& fits = *stage_fits[i];
    v1::CalibrationStageRow* row = out.add_stages();
    row->set_stage(stage.stage);
    std::string names, values;
    for (size_t k = 0; k < fits.size(); ++k) {
      const double fitted = k < stage.fitted.size() ? stage.fitted[k] : fits[k].initial;
      names += (k > 0 ? "; " : "") + ParameterName(fits[k].parameter);
      values += (k > 0 ? "; " : "") + Value(fitted);
      v1::CalibrationParameterRow* p = out.add_parameters();
      p->set_stage(stage.stage);
      p->set_a(fits[k].parameter.a);
      p->set_b(fits[k].parameter.b);
      p->set_field(dem::PairFieldName(fits[k].parameter.field));
      p->set_lo(fits[k].lo);
      p->set_hi(fits[k].hi);
      p->set_initial(fits[k].initial);
      p->set_fitted(fitted);
    }
    row->set_parameters(names);
    row->set_fitted_values(values);
    row->set_misfit(stage.misfit);
    row->set_evaluations(stage.evaluations);
    row->set_converged(stage.converged);
    evaluations += stage.evaluations;
  }
  auto verify = [&](const std::string& quantity, double target, double uncertainty, double value) {
    v1::CalibrationVerificationRow* row = out.add_verification();
    row->set_quantity(quantity);
    row->set_target(target);
    row->set_uncertainty(uncertainty);
    row->set_value(value);
    row->set_residual((value - target) / uncertainty);
  };
  verify("static_angle_deg", c.targets.static_angle_deg, c.uncertainties.static_angle_deg,
         r.verification.static_angle_deg);
  for (size_t i = 0; i < r.verification.drum_angles_deg.size() && i < c.targets.drum_angles_deg.size(); ++i) {
    verify("drum_angle_deg[" + std::to_string(i) + "]", c.targets.drum_angles_deg[i], c.uncertainties.drum_angles_deg[i],
           r.verification.drum_angles_deg[i]);
  }
  for (const dem::SensitivityRow& s : r.sensitivity) {
    v1::CalibrationSensitivityRow* row = out.add_sensitivity();
    row->set_quantity(s.quantity);
    row->set_a(s.parameter.a);
    row->set_b(s.parameter.b);
    row->set_field(dem::PairFieldName(s.parameter.field));
    row->set_derivative(s.derivative);
    row->set_over_range(s.over_range);
  }
  v1::CalibrationSummaryRow* summary = out.add_summary();
  summary->set_verification_misfit(r.verification_misfit);
  summary->set_evaluations(evaluations);
  return out;
}

}  // namespace sorter::worker
