// One jet for the 2D model and the 3D run (twin_jet.h JetSlice2D): with an imported grid
// field the 2D model flies that field's y = 0 slice. Checked against the analytic jet
// sampled onto a grid: the slice of the grid must be the analytic slice to interpolation
// error, and a flight through it must end where the analytic flight ends.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "engine/adjust/flight_2d.h"
#include "engine/fluid/analytic_twin_jet_field.h"
#include "engine/fluid/grid_field.h"
#include "engine/fluid/twin_jet.h"

namespace sorter::engine {
namespace {

// The analytic field on a fine rectilinear grid covering its coupling region.
std::shared_ptr<const fluid::GridField> SampledAnalytic(const TwinJetConfig& config, int nx, int nz) {
  const fluid::AnalyticTwinJetField analytic(config);
  const geometry::Aabb box = analytic.LocalBounds();
  fluid::GridFieldData d;
  for (int i = 0; i < nx; ++i) d.x.push_back(box.min.x() + (box.max.x() - box.min.x()) * i / (nx - 1));
  d.y = {-0.0025, 0.0, 0.0025};
  for (int k = 0; k < nz; ++k) d.z.push_back(box.min.z() + (box.max.z() - box.min.z()) * k / (nz - 1));
  for (double x : d.x) {
    for (double y : d.y) {
      for (double z : d.z) {
        Eigen::Vector3d u = Eigen::Vector3d::Zero();
        analytic.Velocity({x, y, z}, &u);  // zero outside the analytic region
        d.u.insert(d.u.end(), {u.x(), u.y(), u.z()});
      }
    }
  }
  std::shared_ptr<const fluid::GridField> grid;
  EXPECT_TRUE(fluid::GridField::Create(std::move(d), &grid).ok());
  return grid;
}

TEST(JetSlice2DOfAGrid, IsTheAnalyticSliceToInterpolationError) {
  const TwinJetConfig config;
  const auto grid = SampledAnalytic(config, 401, 161);
  const JetPose pose = JetPose::FromAngle(0.004, -0.0185, 30.0);
  const JetSlice2D analytic(TwinJet(config), pose), gridded(TwinJet(config), pose, grid);
  EXPECT_TRUE(gridded.gridded());
  int compared = 0;
  for (double s = 0.02; s <= 0.09; s += 0.005) {
    const double rh = analytic.jet().HalfWidth(s);
    for (double n : {-rh, -0.5 * rh, 0.0, 0.5 * rh, rh}) {
      const Eigen::Vector2d p = pose.outlet + s * pose.axis + n * pose.normal;
      const Eigen::Vector2d ua = analytic.Velocity(p), ug = gridded.Velocity(p);
      // Trilinear error ~ h^2 u'' / 8: with h = 0.25 mm across a profile of width r_h >= 2 mm
      // that is below 1 % of the axis speed.
      EXPECT_LT((ug - ua).norm(), 0.01 * analytic.AxisSpeed(s)) << "s " << s << " n " << n;
      EXPECT_GT(gridded.RegionMargin(p), 0.0);
      ++compared;
    }
  }
  EXPECT_GT(compared, 50);
  EXPECT_NEAR(gridded.AxisSpeed(0.03) / analytic.AxisSpeed(0.03), 1.0, 0.01);
  EXPECT_EQ(gridded.MaxSpeed(), grid->MaxSpeed());
  // Outside the grid's box there is no coupling region.
  EXPECT_LE(gridded.RegionMargin(pose.outlet - 0.01 * pose.axis), 0.0);
}

TEST(JetSlice2DOfAGrid, AFlightThroughItEndsWhereTheAnalyticFlightEnds) {
  const TwinJetConfig config;
  const auto grid = SampledAnalytic(config, 401, 161);
  const JetPose pose = JetPose::FromAngle(0.004, -0.0185, 30.0);
  const JetSlice2D analytic(TwinJet(config), pose), gridded(TwinJet(config), pose, grid);
  FlightPhysics physics;
  IntegrationSettings integration{Integrator::kRungeKutta4, 5e-5, 1e-6, 1e-9};
  const Particle2D particle{2e-4, 4e-5};
  auto fly = [&](const JetSlice2D& jet) {
    FlightSetup setup;
    setup.jet = &jet;
    setup.opening.p0 = Eigen::Vector2d(0.15, -0.02);
    setup.opening.along = Eigen::Vector2d(0.0, 1.0);
    setup.opening.inward = Eigen::Vector2d(1.0, 0.0);
    setup.opening.length = 0.2;
    setup.start_velocity = Eigen::Vector2d(1.5, 0.0);
    return Fly(particle, setup, physics, integration);
  };
  const FlightResult a = fly(analytic), g = fly(gridded);
  ASSERT_TRUE(a.crossed_opening_line);
  ASSERT_TRUE(g.crossed_opening_line);
  EXPECT_TRUE(a.deflected);
  // The jet lifts this particle by centimetres; the grid's sub-percent error moves the
  // crossing by well under a millimetre.
  EXPECT_GT(a.position.y() - (-0.5 * physics.gravity * std::pow(0.15 / 1.5, 2)), 0.01);
  EXPECT_NEAR(g.position.y(), a.position.y(), 1e-3);
}

}  // namespace
}  // namespace sorter::engine
