#include "clients/sorterctl/calibration_format.h"

#include "clients/sorterctl/number_format.h"
#include "clients/sorterctl/text_table.h"

namespace sorter::cli {
namespace {

std::string Count(int64_t n) { return std::to_string(n); }

std::string PlusMinus(double mean, double spread, int decimals) {
  return Fixed(mean, decimals) + " +- " + Fixed(spread, decimals);
}

}  // namespace

std::string FormatStaticReposeTables(const v1::StaticReposeResult& result) {
  TextTable table({{"seed"}, {"angle [deg]"}, {"foot [mm]"}, {"bins"}, {"clumps"}, {"lost"}, {"wall [s]"}});
  for (const v1::StaticReposeRunRow& r : result.runs()) {
    table.AddRow({std::to_string(r.seed()), Fixed(r.angle_deg(), 2), Fixed(r.foot_radius() * 1e3, 1),
                  Count(r.fit_points()), Count(r.clumps()), Count(r.lost()), Fixed(r.wall_time_seconds(), 1)});
  }
  std::string out = "static repose runs\n" + table.Render();
  for (const v1::StaticReposeSummaryRow& s : result.summary()) {
    out += "static repose: " + PlusMinus(s.mean_angle_deg(), s.std_angle_deg(), 2) + " deg over " +
           Count(s.runs()) + " runs\n";
  }
  return out;
}

std::string FormatRotatingDrumTables(const v1::RotatingDrumResult& result) {
  TextTable points({{"speed [rpm]"},
                    {"seed"},
                    {"angle [deg]"},
                    {"centroid [deg]"},
                    {"samples"},
                    {"clumps"},
                    {"lost"},
                    {"wall [s]"}});
  for (const v1::RotatingDrumPointRow& r : result.points()) {
    points.AddRow({Fixed(r.speed_rpm(), 1), std::to_string(r.seed()), PlusMinus(r.angle_deg(), r.angle_std_deg(), 2),
                   Fixed(r.centroid_angle_deg(), 2), Count(r.samples()), Count(r.clumps()), Count(r.lost()),
                   Fixed(r.wall_time_seconds(), 1)});
  }
  TextTable speeds({{"speed [rpm]"}, {"angle [deg]"}, {"std [deg]"}, {"centroid [deg]"}, {"Froude"}});
  for (const v1::RotatingDrumSpeedRow& r : result.speeds()) {
    speeds.AddRow({Fixed(r.speed_rpm(), 1), Fixed(r.mean_angle_deg(), 2), Fixed(r.std_angle_deg(), 2),
                   Fixed(r.mean_centroid_angle_deg(), 2), Fixed(r.froude_number(), 3)});
  }
  std::string out = "rotating drum points\n" + points.Render() + "\nrotating drum speeds\n" + speeds.Render();
  for (const v1::RotatingDrumSummaryRow& s : result.summary()) {
    out += "critical speed (centrifuging): " + Fixed(s.critical_speed_rpm(), 1) + " rpm for R = " +
           Fixed(s.radius() * 1e3, 1) + " mm\n";
  }
  return out;
}

std::string FormatPlateImpactTables(const v1::PlateImpactResult& result) {
  TextTable table({{"seed"},
                   {"m1 [%]"},
                   {"m2 [%]"},
                   {"m3 [%]"},
                   {"missed [%]"},
                   {"remaining [%]"},
                   {"clumps"},
                   {"end [s]"},
                   {"wall [s]"}});
  for (const v1::PlateImpactRunRow& r : result.runs()) {
    table.AddRow({std::to_string(r.seed()), Percent(r.m1()), Percent(r.m2()), Percent(r.m3()),
                  Percent(r.missed_fraction()), Percent(r.remaining_fraction()), Count(r.clumps()),
                  Fixed(r.end_time(), 2), Fixed(r.wall_time_seconds(), 1)});
  }
  for (const v1::PlateImpactSummaryRow& s : result.summary()) {
    table.AddRow({"mean", Percent(s.mean_m1()), Percent(s.mean_m2()), Percent(s.mean_m3())});
    table.AddRow({"std", Percent(s.std_m1()), Percent(s.std_m2()), Percent(s.std_m3())});
  }
  return "plate impact runs\n" + table.Render();
}

std::string FormatCalibrationTables(const v1::CalibrationResult& result) {
  TextTable pairs({{"", Align::kLeft}, {"a", Align::kLeft}, {"b", Align::kLeft}, {"COR"}, {"mu"}, {"mu_r"}});
  for (const v1::CalibrationPairRow& r : result.pairs()) {
    pairs.AddRow({r.fitted() ? "*" : "", r.a(), r.b(), Fixed(r.restitution(), 3), Fixed(r.sliding_friction(), 3),
                  Fixed(r.rolling_friction(), 4)});
  }
  TextTable stages({{"stage", Align::kLeft},
                    {"parameters", Align::kLeft},
                    {"fitted", Align::kLeft},
                    {"misfit"},
                    {"evaluations"},
                    {"converged", Align::kLeft}});
  for (const v1::CalibrationStageRow& r : result.stages()) {
    stages.AddRow({r.stage(), r.parameters(), r.fitted_values(), Fixed(r.misfit(), 3), Count(r.evaluations()),
                   r.converged() ? "yes" : "no"});
  }
  TextTable verification({{"quantity", Align::kLeft}, {"target"}, {"value"}, {"residual"}});
  for (const v1::CalibrationVerificationRow& r : result.verification()) {
    verification.AddRow(
        {r.quantity(), PlusMinus(r.target(), r.uncertainty(), 2), Fixed(r.value(), 2), Fixed(r.residual(), 2)});
  }
  std::string out = "fitted pair table (* = fitted)\n" + pairs.Render() + "\nstages\n" + stages.Render() +
                    "\nverification\n" + verification.Render();
  for (const v1::CalibrationSummaryRow& s : result.summary()) {
    out += "verification misfit " + Fixed(s.verification_misfit(), 3) + " after " + Count(s.evaluations()) +
           " evaluations\n";
  }
  if (!result.sensitivity().empty()) {
    TextTable sensitivity({{"quantity", Align::kLeft},
                           {"a", Align::kLeft},
                           {"b", Align::kLeft},
                           {"field", Align::kLeft},
                           {"d/dp"},
                           {"over range"}});
    for (const v1::CalibrationSensitivityRow& r : result.sensitivity()) {
      sensitivity.AddRow({r.quantity(), r.a(), r.b(), r.field(), Fixed(r.derivative(), 4), Fixed(r.over_range(), 4)});
    }
    out += "\nsensitivity\n" + sensitivity.Render();
  }
  return out;
}

}  // namespace sorter::cli
