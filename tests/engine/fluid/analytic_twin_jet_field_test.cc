// The 3D analytic twin jet against its 2D slice (twin_jet.h), the single-jet limits on
// either side of the merging zone, and its coupling region.
#include "engine/fluid/analytic_twin_jet_field.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sorter::engine::fluid {
namespace {

TEST(AnalyticTwinJetField, ItsMidPlaneIsTheTwoDimensionalSlice) {
  // At y = 0 both outlets are a/2 away, so Reichardt's sum is sqrt 2 times one jet, which is
  // what TwinJet::SliceSpeed writes directly; the two differ only by rounding (a few ulp).
  const TwinJetConfig config;
  const AnalyticTwinJetField field(config);
  const TwinJet slice(config);
  int compared = 0;
  for (double s = 0.0; s <= config.field_length; s += 0.0037) {
    for (double n = -0.02; n <= 0.02; n += 0.0011) {
      Eigen::Vector3d u;
      if (!field.Velocity({s, 0.0, n}, &u) || slice.RegionMargin(s, n) <= 0.0) continue;
      const double expected = slice.SliceSpeed(s, n);
      ASSERT_GT(expected, 0.0);
      EXPECT_NEAR(u.x() / expected, 1.0, 1e-12) << "s = " << s << ", n = " << n;
      EXPECT_EQ(u.y(), 0.0);
      EXPECT_EQ(u.z(), 0.0);
      ++compared;
    }
  }
  EXPECT_GT(compared, 200);
}

TEST(AnalyticTwinJetField, FarFieldIsSqrtTwoTimesOneJet) {
  // Reichardt: far downstream the outlets' offset a/2 is small against r_h and the pair acts
  // like one jet of twice the momentum, u = sqrt 2 u_c. The remaining factor on the axis is
  // exp(-ln2 (a/2)^2 / r_h^2): 1.7 % below at s = L = 0.1 m (r_h = 9.5 mm, a/2 = 1.25 mm),
  // so 2 % bounds it there and the gap must shrink downstream.
  TwinJetConfig config;
  config.field_length = 0.4;
  const AnalyticTwinJetField field(config);
  const TwinJet single(config);
  auto ratio = [&](double s) {
    Eigen::Vector3d u;
    EXPECT_TRUE(field.Velocity({s, 0.0, 0.0}, &u));
    return u.x() / single.CentrelineSpeedSingle(s);
  };
  EXPECT_NEAR(ratio(0.1), std::sqrt(2.0), 0.02 * std::sqrt(2.0));
  EXPECT_LT(std::sqrt(2.0) - ratio(0.4), std::sqrt(2.0) - ratio(0.1));
  EXPECT_NEAR(ratio(0.4), std::sqrt(2.0), 2e-3 * std::sqrt(2.0));
}

TEST(AnalyticTwinJetField, NearTheOutletsEachJetIsAlone) {
  // 2 mm downstream, on outlet +1's axis (y = a/2): r_h = d/2 = 0.8 mm, and the other outlet
  // (a = 2.5 mm away) adds exp(-ln2 a^2/r_h^2)^2 ~ 1e-6 to u^2/u0^2: u = u0 to 1e-6. The
  // sonic source starts the jet from the outlet's own diameter (jet_source.h); the default
  // momentum-equivalent one from 1.85 mm, where the other outlet adds 4e-5.
  TwinJetConfig config;
  config.source = JetSourceModel::kSonicAtAmbientDensity;
  const AnalyticTwinJetField field(config);
  const double u0 = field.jet().exit_velocity();
  for (double y : {0.5 * config.outlet_spacing, -0.5 * config.outlet_spacing}) {
    Eigen::Vector3d u;
    ASSERT_TRUE(field.Velocity({0.002, y, 0.0}, &u));
    EXPECT_NEAR(u.x() / u0, 1.0, 1e-6);
  }
  // Midway between them the speed has fallen to sqrt 2 exp(-ln2 (a/2)^2 / r_h^2) u0.
  Eigen::Vector3d mid;
  ASSERT_TRUE(field.Velocity({0.002, 0.0, 0.0}, &mid));
  const double rh = 0.5 * config.outlet_diameter, half = 0.5 * config.outlet_spacing;
  EXPECT_NEAR(mid.x() / u0, std::sqrt(2.0) * std::exp(-std::log(2.0) * half * half / (rh * rh)), 1e-12);
}

TEST(AnalyticTwinJetField, CouplingRegionIsTheCutoffAroundTheNearerOutlet) {
  const TwinJetConfig config;
  const AnalyticTwinJetField field(config);
  const double s = 0.05, half = 0.5 * config.outlet_spacing;
  const double reach = field.jet().cutoff_factor() * field.jet().HalfWidth(s);
  Eigen::Vector3d u = Eigen::Vector3d::Constant(-1.0);
  // Sideways from outlet +1 along y, and along n.
  EXPECT_TRUE(field.Velocity({s, half + 0.999 * reach, 0.0}, &u));
  EXPECT_FALSE(field.Velocity({s, half + 1.001 * reach, 0.0}, &u));
  EXPECT_TRUE(field.Velocity({s, -half, 0.999 * reach}, &u));
  EXPECT_FALSE(field.Velocity({s, -half, 1.001 * reach}, &u));
  // Along the axis: closed at 0 and L, nothing upstream or beyond.
  EXPECT_TRUE(field.Velocity({0.0, 0.0, 0.0}, &u));
  EXPECT_TRUE(field.Velocity({config.field_length, 0.0, 0.0}, &u));
  const Eigen::Vector3d untouched(7.0, 8.0, 9.0);
  u = untouched;
  EXPECT_FALSE(field.Velocity({-1e-9, 0.0, 0.0}, &u));
  EXPECT_FALSE(field.Velocity({config.field_length + 1e-9, 0.0, 0.0}, &u));
  EXPECT_EQ(u, untouched);
}

TEST(AnalyticTwinJetField, LocalBoundsHoldTheRegion) {
  const TwinJetConfig config;
  const AnalyticTwinJetField field(config);
  const Aabb box = field.LocalBounds();
  int inside = 0;
  for (double s = -0.01; s <= 0.12; s += 0.003) {
    for (double y = -0.04; y <= 0.04; y += 0.0013) {
      for (double n = -0.04; n <= 0.04; n += 0.0013) {
        Eigen::Vector3d u;
        if (field.Velocity({s, y, n}, &u)) {
          ++inside;
          EXPECT_TRUE(box.Contains({s, y, n}));
        }
      }
    }
  }
  EXPECT_GT(inside, 1000);
  // Tight: the widest point of the region at s = L lies on the box's face.
  const double reach = field.jet().cutoff_factor() * field.jet().HalfWidth(config.field_length);
  EXPECT_DOUBLE_EQ(box.max.y(), 0.5 * config.outlet_spacing + reach);
  EXPECT_DOUBLE_EQ(box.max.z(), reach);
}

TEST(AnalyticTwinJetField, RefusesAConfigTheFormulasCannotUse) {
  std::shared_ptr<const AnalyticTwinJetField> field;
  TwinJetConfig bad;
  bad.outlet_diameter = 0.0;
  EngineError e = AnalyticTwinJetField::Create(bad, &field);
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_EQ(e.message, "jet.outlet_diameter: must be > 0 m");
  bad = TwinJetConfig{};
  bad.cutoff_fraction = 1.0;
  EXPECT_EQ(AnalyticTwinJetField::Create(bad, &field).message, "jet.cutoff_fraction: must be in (0, 1)");
  EXPECT_TRUE(AnalyticTwinJetField::Create(TwinJetConfig{}, &field).ok());
  ASSERT_NE(field, nullptr);
}

}  // namespace
}  // namespace sorter::engine::fluid
