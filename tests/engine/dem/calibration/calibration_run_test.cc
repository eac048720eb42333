// The calibration driver against experiments whose response is known: it must follow the
// seed's stage order, recover the identifiable parameters, say which combination the
// static angle fixes, and refuse bad ranges.
#include "engine/dem/calibration/calibration_run.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace sorter::engine::dem {
namespace {

double Value(const MaterialPairTable& t, const std::string& a, const std::string& b, PairField f) {
  MaterialPairValues v;
  EXPECT_TRUE(t.Lookup(a, b, &v).ok());
  return f == PairField::kRestitution ? v.restitution : f == PairField::kSlidingFriction ? v.sliding_friction
                                                                                        : v.rolling_friction;
}

// Linear responses with the seed's structure: the static angle sees only pp friction;
// the drum sees pp and pw friction, each speed with other weights; the plate sees the CORs
// (and pw friction a little, as particles slide).
class LinearExperiments : public CalibrationExperiments {
 public:
  EngineError StaticAngle(const MaterialPairTable& t, double* a) override {
    ++static_calls;
    order += 'a';
    *a = 10.0 + 40.0 * Value(t, "SB", "SB", PairField::kSlidingFriction) +
         300.0 * Value(t, "SB", "SB", PairField::kRollingFriction);
    return EngineError::Ok();
  }
  EngineError DrumAngles(const MaterialPairTable& t, std::vector<double>* a) override {
    ++drum_calls;
    order += 'b';
    const double pp = Value(t, "SB", "SB", PairField::kSlidingFriction);
    const double mu = Value(t, "SB", "SW", PairField::kSlidingFriction);
    const double mr = Value(t, "SB", "SW", PairField::kRollingFriction);
    *a = {20.0 + 10.0 * pp + 20.0 * mu + 100.0 * mr, 22.0 + 10.0 * pp + 10.0 * mu + 600.0 * mr,
          25.0 + 10.0 * pp + 30.0 * mu + 300.0 * mr};
    return EngineError::Ok();
  }
  EngineError PlateFractions(const MaterialPairTable& t, std::array<double, 2>* m) override {
    ++plate_calls;
    order += 'c';
    const double epp = Value(t, "SB", "SB", PairField::kRestitution);
    const double epw = Value(t, "SB", "SW", PairField::kRestitution);
    const double mu = Value(t, "SB", "SW", PairField::kSlidingFriction);
    *m = {0.8 - 0.6 * epw - 0.2 * epp + 0.05 * mu, 0.15 + 0.3 * epw + 0.4 * epp};
    return EngineError::Ok();
  }
  int static_calls = 0, drum_calls = 0, plate_calls = 0;
  std::string order;  // a static, b drum, c plate, one letter per call
};

// Targets made by the fake itself from Tab. 1 (sand-lime brick).
CalibrationConfig TargetsFromTab1(LinearExperiments& ex) {
  CalibrationConfig c = SeedCalibrationConfig("SB", "SW");
  const MaterialPairTable tab1 = SeedMaterialPairTable();
  EXPECT_TRUE(ex.StaticAngle(tab1, &c.targets.static_angle_deg).ok());
  EXPECT_TRUE(ex.DrumAngles(tab1, &c.targets.drum_angles_deg).ok());
  EXPECT_TRUE(ex.PlateFractions(tab1, &c.targets.plate_fractions).ok());
  c.uncertainties.static_angle_deg = 1.0;
  c.uncertainties.drum_angles_deg = {1.0, 1.0, 1.0};
  c.uncertainties.plate_fractions = {0.02, 0.02};
  c.search.max_evaluations = 300;
  c.search.value_tolerance = 1e-12;
  c.search.extent_tolerance = 1e-6;
  ex = LinearExperiments{};
  return c;
}

TEST(CalibrationRun, RecoversTheIdentifiableParametersOfTab1) {
  LinearExperiments ex;
  CalibrationConfig c = TargetsFromTab1(ex);
  c.sensitivity = true;
  CalibrationResult r;
  const EngineError e = RunCalibration(c, ex, 3, &r);
  ASSERT_TRUE(e.ok()) << e.message;
  ASSERT_EQ(r.stages.size(), 3u);
  EXPECT_EQ(r.stages[0].stage, "static_repose");
  EXPECT_EQ(r.stages[1].stage, "rotating_drum");
  EXPECT_EQ(r.stages[2].stage, "plate_impact");
  EXPECT_LT(r.stages[0].misfit, 1e-6);
  // Stage 1 fixes only 40 mu + 300 mu_r (Tab. 1: 40 * 0.19 + 300 * 0.02 = 13.6).
  const double mu = Value(r.fitted, "SB", "SB", PairField::kSlidingFriction);
  const double mr = Value(r.fitted, "SB", "SB", PairField::kRollingFriction);
  EXPECT_NEAR(40.0 * mu + 300.0 * mr, 13.6, 1e-3);
  // Its point on that line shifts every drum angle by 10 (mu - 0.19), which the drum's
  // two parameters can only partly absorb: the drum misfit stays, and says so.
  EXPECT_GE(r.stages[1].misfit, 0.0);
  // The plate's two boxes pin both CORs whatever stage 2 left (mu_w enters m1 weakly).
  EXPECT_LT(r.stages[2].misfit, 1e-6);
  const double mu_w = Value(r.fitted, "SB", "SW", PairField::kSlidingFriction);
  const double epw = Value(r.fitted, "SB", "SW", PairField::kRestitution);
  const double epp = Value(r.fitted, "SB", "SB", PairField::kRestitution);
  EXPECT_NEAR(0.8 - 0.6 * epw - 0.2 * epp + 0.05 * mu_w, c.targets.plate_fractions[0], 1e-4);
  EXPECT_NEAR(0.15 + 0.3 * epw + 0.4 * epp, c.targets.plate_fractions[1], 1e-4);
  // Sensitivity: the static angle does not respond to the CORs (seed A.1), and its
  // response to pp friction is the fake's 40 deg per unit.
  for (const SensitivityRow& row : r.sensitivity) {
    if (row.quantity != "static_angle_deg") continue;
    if (row.parameter.field == PairField::kRestitution) {
      EXPECT_EQ(row.derivative, 0.0);
    }
    if (row.parameter.a == "SB" && row.parameter.b == "SB" && row.parameter.field == PairField::kSlidingFriction) {
      EXPECT_NEAR(row.derivative, 40.0, 1e-9);
      EXPECT_NEAR(row.over_range, 40.0 * 0.95, 1e-9);
    }
  }
  EXPECT_EQ(r.sensitivity.size(), 6u * 6u);  // 6 parameters x (1 + 3 + 2) quantities
  // Stage 4 reruns the angles with the final table: the static angle still on target.
  EXPECT_NEAR(r.verification.static_angle_deg, c.targets.static_angle_deg, 1e-3);
}

TEST(CalibrationRun, RecoversTab1WhenTheStaticStageFitsOneParameter) {
  // With pp rolling friction known (fixed at Tab. 1), every stage is identifiable and the
  // fit must return Tab. 1 itself.
  LinearExperiments ex;
  CalibrationConfig c = TargetsFromTab1(ex);
  c.start.Set("SB", "SB", {0.19, 0.5, 0.02});
  c.static_repose.pop_back();
  CalibrationResult r;
  ASSERT_TRUE(RunCalibration(c, ex, 3, &r).ok());
  EXPECT_NEAR(Value(r.fitted, "SB", "SB", PairField::kSlidingFriction), 0.19, 1e-4);
  EXPECT_NEAR(Value(r.fitted, "SB", "SW", PairField::kSlidingFriction), 0.4, 1e-3);
  EXPECT_NEAR(Value(r.fitted, "SB", "SW", PairField::kRollingFriction), 7.5e-3, 1e-4);
  EXPECT_NEAR(Value(r.fitted, "SB", "SB", PairField::kRestitution), 0.19, 1e-3);
  EXPECT_NEAR(Value(r.fitted, "SB", "SW", PairField::kRestitution), 0.19, 1e-3);
  // The seed's order: all static runs of stage 1 come before the drum's, and so on; the
  // verification adds one static and one drum run.
  EXPECT_GT(ex.static_calls, 1);
  EXPECT_GT(ex.drum_calls, 1);
  EXPECT_GT(ex.plate_calls, 1);
  ASSERT_GE(ex.order.size(), 2u);
  const std::string stages = ex.order.substr(0, ex.order.size() - 2);
  EXPECT_TRUE(std::is_sorted(stages.begin(), stages.end())) << ex.order;
  EXPECT_EQ(ex.order.substr(ex.order.size() - 2), "ab");  // the verification
}

TEST(CalibrationRun, RefusesAnEmptyRangeAndAnInitialValueOutside) {
  LinearExperiments ex;
  CalibrationConfig c = TargetsFromTab1(ex);
  c.drum[0].lo = 0.6;
  c.drum[0].hi = 0.6;
  CalibrationResult r;
  EngineError e = RunCalibration(c, ex, 3, &r);
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_EQ(e.message, "calibration.rotating_drum (SB, SW).sliding_friction: the range [0.6, 0.6] is empty");
  EXPECT_EQ(ex.drum_calls + ex.static_calls + ex.plate_calls, 0);  // nothing ran
  c = TargetsFromTab1(ex);
  c.plate[1].initial = 0.95;
  e = RunCalibration(c, ex, 3, &r);
  EXPECT_NE(e.message.find("calibration.plate_impact (SB, SW).restitution.initial"), std::string::npos) << e.message;
  c = TargetsFromTab1(ex);
  e = RunCalibration(c, ex, 2, &r);  // targets for 3 speeds, a drum with 2
  EXPECT_NE(e.message.find("calibration.targets.drum_angles_deg"), std::string::npos) << e.message;
}

}  // namespace
}  // namespace sorter::engine::dem
