// The nozzle bar: slabs tile y, a point feels only its own slab's nozzle in that nozzle's
// frame, valves scale the speed, and the world frame follows the jet angle.
#include "engine/fluid/nozzle_bar.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <vector>

#include "engine/fluid/analytic_twin_jet_field.h"

namespace sorter::engine::fluid {
namespace {

// A field that reports where it was asked: u_local = p_local, inside |p| <= 1 m. The
// test can then read the local coordinates the bar computed.
class EchoField final : public SingleNozzleField {
 public:
  bool Velocity(const Eigen::Vector3d& p, Eigen::Vector3d* u) const override {
    if (p.norm() > 1.0) return false;
    *u = p;
    return true;
  }
  Aabb LocalBounds() const override {
    Aabb b;
    b.min = Eigen::Vector3d::Constant(-1.0);
    b.max = Eigen::Vector3d::Constant(1.0);
    return b;
  }
  double MaxSpeed() const override { return 1.0; }  // |u| = |p| <= 1
};

// A field that is uniform (1, 0, 0) along its axis within a box.
class UniformField final : public SingleNozzleField {
 public:
  bool Velocity(const Eigen::Vector3d& p, Eigen::Vector3d* u) const override {
    if (!LocalBounds().Contains(p)) return false;
    *u = Eigen::Vector3d::UnitX();
    return true;
  }
  Aabb LocalBounds() const override {
    Aabb b;
    b.min = Eigen::Vector3d(0.0, -0.01, -0.002);
    b.max = Eigen::Vector3d(0.05, 0.01, 0.002);
    return b;
  }
  double MaxSpeed() const override { return 1.0; }
};

NozzleBarConfig Config(double beta_deg) {
  NozzleBarConfig c;
  c.outlet_x = 0.004;
  c.outlet_z = -0.0185;
  c.jet_angle_deg = beta_deg;
  return c;
}

TEST(NozzleBar, SlabsTileTheBarAlongY) {
  const NozzleBar bar(Config(0.0), std::make_shared<EchoField>());
  // 32 slabs of 5 mm centred on y = 0.07: from 0.07 - 0.08 = -0.01 to 0.15.
  EXPECT_EQ(bar.NozzleAt(-0.0100001), -1);
  EXPECT_EQ(bar.NozzleAt(-0.0099999), 0);
  EXPECT_EQ(bar.NozzleAt(0.0001), 2);  // slab 2 is [0, 5 mm)
  EXPECT_EQ(bar.NozzleAt(0.0049), 2);
  EXPECT_EQ(bar.NozzleAt(0.0051), 3);
  EXPECT_EQ(bar.NozzleAt(0.07 + 1e-9), 16);
  EXPECT_EQ(bar.NozzleAt(0.07 - 1e-9), 15);
  EXPECT_EQ(bar.NozzleAt(0.1499999), 31);
  EXPECT_EQ(bar.NozzleAt(0.1500001), -1);
  for (int k = 0; k < 32; ++k) EXPECT_EQ(bar.NozzleAt(bar.NozzleCentre(k).y()), k);
  EXPECT_NEAR(bar.NozzleCentre(0).y(), -0.0075, 1e-15);
}

TEST(NozzleBar, APointFeelsOnlyItsSlabsNozzleInThatNozzlesFrame) {
  const double beta = 30.0;
  const NozzleBar bar(Config(beta), std::make_shared<EchoField>());
  std::vector<double> open(32, 1.0);
  const double b = beta * std::numbers::pi / 180.0;
  const Eigen::Vector3d a(std::cos(b), 0.0, std::sin(b)), n(-std::sin(b), 0.0, std::cos(b));
  for (int k : {0, 7, 31}) {
    // 3 cm along the axis, 1 mm off it along n, 2 mm off the nozzle centre in y.
    const Eigen::Vector3d p = bar.NozzleCentre(k) + 0.03 * a + 0.001 * n + Eigen::Vector3d(0.0, 0.002, 0.0);
    Eigen::Vector3d u;
    ASSERT_TRUE(bar.AirVelocity(p, open.data(), &u));
    // EchoField returns the local point, which the bar turns back to the world: u_world =
    // R^T (R (p - c_k)) = p - c_k of nozzle k, not of a neighbour.
    EXPECT_LT((u - (p - bar.NozzleCentre(k))).norm(), 1e-15);
    // And the local coordinates themselves are (s, y, n) = (0.03, 0.002, 0.001).
    const Eigen::Vector3d local = bar.WorldToLocal() * u;
    EXPECT_LT((local - Eigen::Vector3d(0.03, 0.002, 0.001)).norm(), 1e-15);
  }
  // n = a x y, and the rows of the rotation are a, y, n.
  EXPECT_LT((Eigen::Vector3d(bar.WorldToLocal().row(2)) - a.cross(Eigen::Vector3d::UnitY())).norm(), 1e-16);
  EXPECT_LT((Eigen::Vector3d(bar.WorldToLocal().row(0)) - a).norm(), 1e-16);
}

TEST(NozzleBar, ValvesScaleOrSilenceTheirOwnSlabOnly) {
  const NozzleBar bar(Config(29.6), std::make_shared<UniformField>());
  const double b = 29.6 * std::numbers::pi / 180.0;
  const Eigen::Vector3d a(std::cos(b), 0.0, std::sin(b));
  std::vector<double> open(32, 0.0);
  open[5] = 1.0;
  open[6] = 0.5;
  Eigen::Vector3d u;
  // Open: the field's unit speed along the world axis.
  ASSERT_TRUE(bar.AirVelocity(bar.NozzleCentre(5) + 0.02 * a, open.data(), &u));
  EXPECT_LT((u - a).norm(), 1e-15);
  // Half open: half the speed.
  ASSERT_TRUE(bar.AirVelocity(bar.NozzleCentre(6) + 0.02 * a, open.data(), &u));
  EXPECT_LT((u - 0.5 * a).norm(), 1e-15);
  // Closed: no air, though the field would reach there, and the neighbours' open valves do
  // not leak into its slab.
  const Eigen::Vector3d untouched(9.0, 9.0, 9.0);
  u = untouched;
  EXPECT_FALSE(bar.AirVelocity(bar.NozzleCentre(4) + 0.02 * a, open.data(), &u));
  EXPECT_FALSE(bar.AirVelocity(bar.NozzleCentre(7) + 0.02 * a, open.data(), &u));
  // Off the bar and outside the field's region.
  EXPECT_FALSE(bar.AirVelocity(Eigen::Vector3d(0.03, -0.02, 0.0), open.data(), &u));
  EXPECT_FALSE(bar.AirVelocity(bar.NozzleCentre(5) - 0.001 * a, open.data(), &u));
  EXPECT_EQ(u, untouched);
}

TEST(NozzleBar, HalfOpenAnalyticJetHasHalfTheSpeed) {
  std::shared_ptr<const AnalyticTwinJetField> jet;
  ASSERT_TRUE(AnalyticTwinJetField::Create(TwinJetConfig{}, &jet).ok());
  const NozzleBar bar(Config(29.6), jet);
  const double b = 29.6 * std::numbers::pi / 180.0;
  const Eigen::Vector3d a(std::cos(b), 0.0, std::sin(b));
  const Eigen::Vector3d p = bar.NozzleCentre(12) + 0.03 * a;
  std::vector<double> full(32, 1.0), half(32, 0.5);
  Eigen::Vector3d u_full, u_half;
  ASSERT_TRUE(bar.AirVelocity(p, full.data(), &u_full));
  ASSERT_TRUE(bar.AirVelocity(p, half.data(), &u_half));
  EXPECT_EQ(u_half, 0.5 * u_full);
  // On the axis 3 cm out, the world velocity is the slice speed along a.
  EXPECT_NEAR(u_full.norm() / jet->jet().SliceSpeed(0.03, 0.0), 1.0, 1e-12);
  EXPECT_NEAR(u_full.normalized().dot(a), 1.0, 1e-15);
}

TEST(NozzleBar, CouplingBoundsHoldEveryCoupledPoint) {
  std::shared_ptr<const AnalyticTwinJetField> jet;
  ASSERT_TRUE(AnalyticTwinJetField::Create(TwinJetConfig{}, &jet).ok());
  const NozzleBar bar(Config(29.6), jet);
  std::vector<double> open(32, 1.0);
  const Aabb box = bar.CouplingBounds();
  EXPECT_DOUBLE_EQ(box.min.y(), -0.01);  // clipped to the bar
  EXPECT_DOUBLE_EQ(box.max.y(), 0.15);
  int coupled = 0;
  for (double x = -0.05; x <= 0.15; x += 0.004)
    for (double y = -0.02; y <= 0.16; y += 0.0037)
      for (double z = -0.06; z <= 0.08; z += 0.003) {
        Eigen::Vector3d u;
        if (bar.AirVelocity({x, y, z}, open.data(), &u)) {
          ++coupled;
          EXPECT_TRUE(box.Contains({x, y, z}));
        }
      }
  EXPECT_GT(coupled, 1000);
}

TEST(NozzleBar, RefusesABadConfigByName) {
  NozzleBarConfig c;
  c.nozzle_count = 0;
  EXPECT_EQ(ValidateNozzleBarConfig(c).message, "nozzle_bar.nozzle_count: must be >= 1");
  c = NozzleBarConfig{};
  c.pitch = -1.0;
  EXPECT_EQ(ValidateNozzleBarConfig(c).message, "nozzle_bar.pitch: must be > 0 m");
  EXPECT_TRUE(ValidateNozzleBarConfig(NozzleBarConfig{}).ok());
}

}  // namespace
}  // namespace sorter::engine::fluid
