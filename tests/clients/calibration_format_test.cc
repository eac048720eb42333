// sorterctl's tables of the calibration run kinds (clients/sorterctl/calibration_format.h),
// reached through `results --format table` (FormatResultsText).
#include "clients/sorterctl/calibration_format.h"

#include <gtest/gtest.h>

#include <string>

#include "clients/sorterctl/result_tables_format.h"

namespace sorter::cli {
namespace {

void ExpectHas(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "missing \"" << part << "\" in\n" << text;
}

TEST(CalibrationFormat, PlateImpactRunsAndSummaryInPercent) {
  v1::Results r;
  v1::PlateImpactResult* p = r.mutable_plate_impact();
  v1::PlateImpactRunRow* run = p->add_runs();
  run->set_seed(3);
  run->set_m1(0.125);
  run->set_m2(0.75);
  run->set_m3(0.1);
  run->set_missed_fraction(0.025);
  v1::PlateImpactSummaryRow* s = p->add_summary();
  s->set_runs(1);
  s->set_mean_m2(0.75);
  const std::string text = FormatResultsText(r);
  ExpectHas(text, "plate impact runs");
  ExpectHas(text, "m1 [%]");
  ExpectHas(text, "12.5");
  ExpectHas(text, "75.0");
  ExpectHas(text, "mean");
}

TEST(CalibrationFormat, DrumShowsTheCriticalSpeed) {
  v1::Results r;
  v1::RotatingDrumResult* d = r.mutable_rotating_drum();
  v1::RotatingDrumSpeedRow* speed = d->add_speeds();
  speed->set_speed_rpm(15);
  speed->set_mean_angle_deg(34.25);
  v1::RotatingDrumSummaryRow* s = d->add_summary();
  s->set_critical_speed_rpm(133.758);
  s->set_radius(0.05);
  const std::string text = FormatResultsText(r);
  ExpectHas(text, "rotating drum speeds");
  ExpectHas(text, "34.25");
  ExpectHas(text, "critical speed (centrifuging): 133.8 rpm for R = 50.0 mm");
}

TEST(CalibrationFormat, CalibrationMarksFittedPairsAndStages) {
  v1::CalibrationResult c;
  v1::CalibrationPairRow* pair = c.add_pairs();
  pair->set_a("SB");
  pair->set_b("SW");
  pair->set_restitution(0.19);
  pair->set_sliding_friction(0.412);
  pair->set_fitted(true);
  v1::CalibrationStageRow* stage = c.add_stages();
  stage->set_stage("rotating_drum");
  stage->set_parameters("SB-SW sliding_friction");
  stage->set_fitted_values("0.412");
  stage->set_converged(true);
  v1::CalibrationVerificationRow* v = c.add_verification();
  v->set_quantity("drum_angle_deg[0]");
  v->set_target(34);
  v->set_uncertainty(1.5);
  const std::string text = FormatCalibrationTables(c);
  ExpectHas(text, "fitted pair table (* = fitted)");
  ExpectHas(text, "*  SB  SW");
  ExpectHas(text, "0.412");
  ExpectHas(text, "SB-SW sliding_friction");
  ExpectHas(text, "34.00 +- 1.50");
  EXPECT_EQ(text.find("sensitivity"), std::string::npos);  // none computed
}

}  // namespace
}  // namespace sorter::cli
