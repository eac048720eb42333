// Stress cases of the sorting stage (issue 5): a feed that stacks particles on the belt
// (the run warns that optical sorting's operating limit is passed), and the reject
// container of the 2D adjustment model turned to 0 and to 90 degrees.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "engine/adjust/flight_2d.h"
#include "engine/core/run_observer.h"
#include "engine/sorting/run/feed_occupancy.h"
#include "engine/sorting/run/sorting_run.h"
#include "engine/sorting/run/sorting_shapes.h"
#include "tests/engine/sorting/run/sorting_test_config.h"

namespace sorter::engine {
namespace {

TEST(StressFeed, StackingMassFlowWarnsThatTheOperatingLimitIsPassed) {
  sorting::SortingRunConfig c = sorting::testing::TestSortingConfig(0.5);
  const sorting::SortingShapes shapes = sorting::BuildSortingShapes(c);
  // The estimate is linear in mass flow and inverse in belt speed (exactly, by its form).
  c.mass_flow = 0.1;
  const double at_100 = sorting::ExpectedFeedCoverage(c, shapes);
  c.mass_flow = 0.2;
  EXPECT_NEAR(sorting::ExpectedFeedCoverage(c, shapes), 2.0 * at_100, 1e-12);
  // Against the seed (PHYSICS.md §8): 500 g/s at 0.9 m/s measures about 50 % occupancy.
  // Tolerance 30 %: the estimate assumes belt speed and flat-lying, non-touching particles
  // (feed_occupancy.h), errors of tens of per cent in either direction.
  c.mass_flow = 0.5;
  c.geometry.belt_velocity = 0.9;
  const double seed_point = sorting::ExpectedFeedCoverage(c, shapes);
  std::printf("expected coverage: %.3f at 100 g/s and 0.5 m/s, %.3f at the seed's 500 g/s and 0.9 m/s\n", at_100,
              seed_point);
  EXPECT_NEAR(seed_point, 0.5, 0.3 * 0.5);
  // The seed's reference 100 g/s at 1.1 m/s: no warning.
  c.mass_flow = 0.1;
  c.geometry.belt_velocity = 1.1;
  EXPECT_TRUE(sorting::FeedOccupancyWarnings(c, shapes).empty());

  // 2 kg/s on a 0.5 m/s belt: more than a monolayer. A short run completes and warns.
  c = sorting::testing::TestSortingConfig(0.5);
  c.arrangement_source = sorting::ArrangementSource::kExplicit;
  c.mass_flow = 2.0;
  c.duration = 0.02;
  c.warmup = 0.0;
  ASSERT_GT(sorting::ExpectedFeedCoverage(c, shapes), 1.0);
  sorting::SortingRunResult r;
  const EngineError e = sorting::RunSorting(c, NullObserver(), &r);
  ASSERT_TRUE(e.ok()) << e.message;
  ASSERT_EQ(r.warnings.size(), 1u);
  std::printf("warning: %s\n", r.warnings[0].c_str());
  EXPECT_NE(r.warnings[0].find("operating limit of 50 %"), std::string::npos);
  EXPECT_NE(r.warnings[0].find("stack"), std::string::npos);
}

// A flight from the belt edge toward `opening` with the jet far away and never open.
FlightSetup NoJetSetup(const OpeningLine& opening, const Eigen::Vector2d& v0) {
  static const JetSlice2D jet(TwinJet{TwinJetConfig{}}, JetPose::FromAngle(5.0, 5.0, 0.0));
  FlightSetup s;
  s.jet = &jet;
  s.jet_open_time = 1e9;
  s.jet_close_time = 2e9;
  s.opening = opening;
  s.start_velocity = v0;
  return s;
}

// A particle through the reject opening turned to alpha; the crossing against the exact
// parabola.
FlightResult FlyTo(double alpha_deg, const Eigen::Vector2d& v0, double x0, double z0) {
  RejectContainerPlacement c;
  c.x = x0;
  c.z = z0;
  c.opening_angle_deg = alpha_deg;
  c.opening_length = 0.2;
  return Fly({1e-4, 3e-5}, NoJetSetup(RejectOpening(c), v0), FlightPhysics{}, IntegrationSettings{});
}

// The area of the default reject container turned to alpha (shoelace formula).
double ContainerArea(double alpha_deg, RejectContainerPlacement* c) {
  c->opening_angle_deg = alpha_deg;
  const Quad q = RejectContainerQuad(*c);
  double twice = 0.0;
  for (int i = 0; i < 4; ++i) twice += q[i].x() * q[(i + 1) % 4].y() - q[(i + 1) % 4].x() * q[i].y();
  return std::abs(twice) / 2;
}

// Decision (documented in scenarios/stress/README.md): the engine's 2D geometry is defined
// for every alpha in [0, 180] deg and behaves at both ends of the service's range; the
// service refuses alpha outside (0, 180) naming the field (server/scenario_validation.cc).
TEST(StressContainer2D, TurnedTo0DegreesTheOpeningIsHorizontalAndFacesDown) {
  // alpha = 0: the opening runs from P0 straight upstream, its inward normal (sin a, cos a)
  // = +z: the container lies above it, so only a rising particle enters. A particle thrown
  // up at (1, 2) m/s reaches z = 0.1 m first at t = (2 - sqrt(4 - 2 g 0.1)) / g.
  const double g = 9.81, t = (2.0 - std::sqrt(4.0 - 2.0 * g * 0.1)) / g;
  const FlightResult up = FlyTo(0.0, {1.0, 2.0}, 0.25, 0.1);
  ASSERT_TRUE(up.crossed_opening_line);
  EXPECT_NEAR(up.time, t, 1e-12);
  EXPECT_NEAR(up.opening_coordinate, 0.25 - t, 1e-12);  // along = (-1, 0) from P0
  // Angle between the path (1, 2 - g t) and the opening's direction (-1, 0).
  const double angle = std::acos(-1.0 / std::hypot(1.0, 2.0 - g * t)) * 180.0 / std::numbers::pi;
  EXPECT_NEAR(up.crossing_angle_deg, angle, 1e-9);
  EXPECT_FALSE(up.numerical_failure);
  // A particle falling through the same line comes from behind it: never counted.
  const FlightResult down = FlyTo(0.0, {1.0, 0.0}, 0.25, -0.1);
  EXPECT_FALSE(down.crossed_opening_line);
  EXPECT_FALSE(down.numerical_failure);
  // The container is a proper quad: its area is l_c x depth.
  RejectContainerPlacement c;
  EXPECT_NEAR(ContainerArea(0.0, &c), c.opening_length * c.depth, 1e-15);
}

TEST(StressContainer2D, TurnedTo90DegreesTheOpeningIsVerticalAndFacesTheBelt) {
  // alpha = 90: a vertical opening through P0, inward +x. A horizontal throw at 1.7 m/s
  // crosses x = 0.2 m at t = 0.2 / 1.7 and z = -g t^2 / 2, i.e. opening coordinate
  // z - z0 (along = (0, 1)).
  const double g = 9.81, t = 0.2 / 1.7, z = -0.5 * g * t * t;
  const FlightResult f = FlyTo(90.0, {1.7, 0.0}, 0.2, -0.15);
  ASSERT_TRUE(f.crossed_opening_line);
  EXPECT_NEAR(f.time, t, 1e-12);
  EXPECT_NEAR(f.opening_coordinate, z + 0.15, 1e-12);
  const double angle = std::acos((-g * t) / std::hypot(1.7, g * t)) * 180.0 / std::numbers::pi;
  EXPECT_NEAR(f.crossing_angle_deg, angle, 1e-9);
  RejectContainerPlacement c;
  EXPECT_NEAR(ContainerArea(90.0, &c), c.opening_length * c.depth, 1e-15);
}

TEST(StressFlight2D, ANonFiniteStateStopsTheFlightWhereItHappened) {
  // A particle of 1e-300 kg with a 1 cm^2 area under drag everywhere: the drag per mass
  // overflows to Inf in the first step. The flight must stop there, flagged, with the time
  // it reached (the adjustment study turns the flag into kNumerical).
  RejectContainerPlacement c;
  c.opening_angle_deg = 90.0;
  FlightPhysics physics;
  physics.air_drag_in_free_flight = true;
  const FlightResult f = Fly({1e-300, 1e-4}, NoJetSetup(RejectOpening(c), {1.0, 0.0}), physics, IntegrationSettings{});
  EXPECT_TRUE(f.numerical_failure);
  EXPECT_FALSE(f.crossed_opening_line);
  EXPECT_TRUE(std::isfinite(f.time));
  EXPECT_LT(f.time, 1e-3) << "it ran on after the state went non-finite";
}

}  // namespace
}  // namespace sorter::engine
