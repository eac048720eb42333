#include "engine/adjust/flight_2d.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sorter::engine {
namespace {

// A vertical opening at x = X spanning z in [-1, 1]: alpha = 90 deg.
OpeningLine VerticalLineAt(double x) {
  RejectContainerPlacement c;
  c.x = x;
  c.z = -1.0;
  c.opening_angle_deg = 90.0;
  c.opening_length = 2.0;
  return RejectOpening(c);
}

FlightSetup ClosedJetSetup(const JetSlice2D& jet, double x_line, double v0) {
  FlightSetup s;
  s.jet = &jet;
  s.jet_open_time = 1e9;  // never opens
  s.jet_close_time = 2e9;
  s.opening = VerticalLineAt(x_line);
  s.start_velocity = {v0, 0.0};
  return s;
}

TEST(Fly, WithoutJetAndDragFollowsTheExactParabola) {
  const JetSlice2D jet(TwinJet{TwinJetConfig{}}, JetPose::FromAngle(0.0, -0.02, 30.0));
  FlightPhysics physics;
  const double v0 = 1.7, x = 0.2;
  const FlightResult f = Fly({1e-4, 3e-5}, ClosedJetSetup(jet, x, v0), physics, IntegrationSettings{});
  ASSERT_TRUE(f.crossed_opening_line);
  const double t = x / v0;
  EXPECT_NEAR(f.time, t, 1e-14);
  EXPECT_NEAR(f.position.y(), -0.5 * physics.gravity * t * t, 1e-14);
  EXPECT_NEAR(f.velocity.y(), -physics.gravity * t, 1e-13);
  EXPECT_FALSE(f.deflected);
  EXPECT_EQ(f.steps, 0);  // ballistic segments are evaluated in closed form
}

TEST(Fly, QuadraticDragInStillAirMatchesTheClosedForm) {
  // g = 0, drag everywhere, still air: dv/dt = -k v^2 with k = rho c_D A / (2 m), so
  // x(t) = ln(1 + k v0 t) / k, and the line at X is reached at t = (e^{kX} - 1)/(k v0)
  // with speed v0 e^{-kX}.
  const JetSlice2D jet(TwinJet{TwinJetConfig{}}, JetPose::FromAngle(5.0, 5.0, 0.0));  // far away
  FlightPhysics physics;
  physics.gravity = 0.0;
  physics.air_drag_in_free_flight = true;
  const Particle2D p{2e-5, 4e-5};
  const double k = 0.5 * physics.air_density * physics.drag_coefficient * p.area / p.mass;
  const double v0 = 2.0, x = 0.3;
  const double t_exact = (std::exp(k * x) - 1.0) / (k * v0);
  const double v_exact = v0 * std::exp(-k * x);
  for (Integrator i : {Integrator::kRungeKutta4, Integrator::kDormandPrince45}) {
    IntegrationSettings s{i, 1e-4, 1e-11, 1e-13};
    const FlightResult f = Fly(p, ClosedJetSetup(jet, x, v0), physics, s);
    ASSERT_TRUE(f.crossed_opening_line) << IntegratorName(i);
    EXPECT_NEAR(f.time, t_exact, 1e-9 * t_exact) << IntegratorName(i);
    EXPECT_NEAR(f.velocity.x(), v_exact, 1e-9 * v_exact) << IntegratorName(i);
  }
  // Forward Euler is first order: its error halves with the step.
  auto euler_error = [&](double h) {
    const FlightResult f = Fly(p, ClosedJetSetup(jet, x, v0), physics, {Integrator::kForwardEuler, h, 0, 0});
    return std::abs(f.velocity.x() - v_exact);
  };
  EXPECT_NEAR(euler_error(2e-4) / euler_error(1e-4), 2.0, 0.1);
}

TEST(Fly, AnOpenJetDeflectsTheParticleUpward) {
  // Jet from below blowing up at 60 deg through the path just past the belt edge.
  const JetSlice2D jet(TwinJet{TwinJetConfig{}}, JetPose::FromAngle(0.0, -0.03, 60.0));
  FlightSetup s;
  s.jet = &jet;
  s.opening = VerticalLineAt(0.15);
  s.start_velocity = {1.5, 0.0};
  const FlightResult undeflected = Fly({1e-4, 3e-5}, ClosedJetSetup(jet, 0.15, 1.5), FlightPhysics{}, {});
  const FlightResult f = Fly({1e-4, 3e-5}, s, FlightPhysics{}, {});
  ASSERT_TRUE(f.crossed_opening_line);
  EXPECT_TRUE(f.deflected);
  EXPECT_GT(f.position.y(), undeflected.position.y() + 0.02);
  EXPECT_GT(f.velocity.y(), 0.0);
  EXPECT_FALSE(f.numerical_failure);
}

TEST(Fly, HeavierParticlesAreDeflectedLess) {
  const JetSlice2D jet(TwinJet{TwinJetConfig{}}, JetPose::FromAngle(0.0, -0.03, 60.0));
  FlightSetup s;
  s.jet = &jet;
  s.opening = VerticalLineAt(0.15);
  s.start_velocity = {1.5, 0.0};
  const FlightResult light = Fly({2e-5, 3e-5}, s, FlightPhysics{}, {});
  const FlightResult heavy = Fly({4e-4, 3e-5}, s, FlightPhysics{}, {});
  EXPECT_GT(light.velocity.norm(), heavy.velocity.norm());
}

TEST(Fly, ValveWindowLimitsTheKick) {
  const JetSlice2D jet(TwinJet{TwinJetConfig{}}, JetPose::FromAngle(0.0, -0.03, 60.0));
  FlightSetup open = {};
  open.jet = &jet;
  open.opening = VerticalLineAt(0.15);
  open.start_velocity = {1.5, 0.0};
  const Parabola path{Eigen::Vector2d::Zero(), open.start_velocity, 9.81};
  const double t_in = FirstEntryIntoJet(path, jet, 0.0, 1.0);
  ASSERT_TRUE(std::isfinite(t_in));
  EXPECT_TRUE(jet.Inside(path.At(t_in + 1e-9)));
  EXPECT_FALSE(jet.Inside(path.At(t_in - 1e-9)));
  FlightSetup pulse = open;
  pulse.jet_open_time = t_in;
  pulse.jet_close_time = t_in + 1e-3;
  const FlightResult always = Fly({1e-4, 3e-5}, open, FlightPhysics{}, {});
  const FlightResult short_pulse = Fly({1e-4, 3e-5}, pulse, FlightPhysics{}, {});
  ASSERT_TRUE(short_pulse.deflected);
  EXPECT_LT(short_pulse.velocity.y(), always.velocity.y());
}

}  // namespace
}  // namespace sorter::engine
