// Bad input is refused before anything runs, with the field named.
#include <gtest/gtest.h>

#include "engine/dem/calibration/plate_impact.h"
#include "engine/dem/calibration/rotating_drum.h"
#include "engine/dem/calibration/static_repose.h"

namespace sorter::engine::dem {
namespace {

bool Mentions(const EngineError& e, const std::string& text) { return e.message.find(text) != std::string::npos; }

TEST(RotatingDrumRefusal, FillFractionOutsideTheOpenUnitInterval) {
  for (double f : {0.0, 1.0, -0.2, 1.5}) {
    RotatingDrumConfig c;
    c.fill_fraction = f;
    const EngineError e = ValidateRotatingDrum(c);
    EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig) << f;
    EXPECT_TRUE(Mentions(e, "rotating_drum.fill_fraction: must be in (0, 1)")) << e.message;
  }
  RotatingDrumConfig ok;
  EXPECT_TRUE(ValidateRotatingDrum(ok).ok()) << ValidateRotatingDrum(ok).message;
}

TEST(RotatingDrumRefusal, SpeedPastCentrifugingNamesTheCriticalSpeed) {
  // R = 0.05 m: n_c = (1/2 pi) sqrt(9.81 / 0.05) = 2.2293 rev/s = 133.76 rpm.
  EXPECT_NEAR(CriticalDrumSpeedRpm(0.05, 9.81), 133.76, 0.01);
  RotatingDrumConfig c;
  c.radius = 0.05;
  c.speeds_rpm = {10.0, 140.0};
  const EngineError e = ValidateRotatingDrum(c);
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_TRUE(Mentions(e, "rotating_drum.speeds_rpm: 140 rpm")) << e.message;
  EXPECT_TRUE(Mentions(e, "2.229 rev/s (133.8 rpm)")) << e.message;
  c.speeds_rpm = {133.0};  // just below: accepted
  EXPECT_TRUE(ValidateRotatingDrum(c).ok());
  c.speeds_rpm = {};
  EXPECT_TRUE(Mentions(ValidateRotatingDrum(c), "rotating_drum.speeds_rpm: at least one"));
}

TEST(StaticReposeRefusal, NamesTheField) {
  StaticReposeConfig c;
  EXPECT_TRUE(ValidateStaticRepose(c).ok()) << ValidateStaticRepose(c).message;
  c.lift_speed = 0.0;
  EXPECT_TRUE(Mentions(ValidateStaticRepose(c), "static_repose.lift_speed"));
  c = StaticReposeConfig{};
  c.seeds.clear();
  EXPECT_TRUE(Mentions(ValidateStaticRepose(c), "static_repose.seeds"));
  c = StaticReposeConfig{};
  c.particles.sphere_radius = 0.0;
  EXPECT_TRUE(Mentions(ValidateStaticRepose(c), "static_repose.particles.sphere_radius"));
}

TEST(StaticReposeRefusal, AMissingPairIsNamedAtRunTime) {
  StaticReposeConfig c;
  c.floor_material = "glass";
  StaticReposeResult r;
  const EngineError e = RunStaticRepose(c, NullObserver(), &r);
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_TRUE(Mentions(e, "glass")) << e.message;
}

TEST(PlateImpactRefusal, EmptyBoxAndRimAbovePlate) {
  PlateImpactConfig c;
  EXPECT_TRUE(ValidatePlateImpact(c).ok()) << ValidatePlateImpact(c).message;
  c.box_edges = {0.0, 0.1, 0.1, 0.2};
  EXPECT_TRUE(Mentions(ValidatePlateImpact(c), "plate_impact.box_edges"));
  c = PlateImpactConfig{};
  c.box_rim_z = 0.0;
  EXPECT_TRUE(Mentions(ValidatePlateImpact(c), "plate_impact.box_rim_z"));
  c = PlateImpactConfig{};
  c.plate_angle_deg = 90.0;
  EXPECT_TRUE(Mentions(ValidatePlateImpact(c), "plate_impact.plate_angle_deg"));
}

}  // namespace
}  // namespace sorter::engine::dem
