// Each term of the adjustment objective (engine/adjust/objective.h, seed eq. 15) against
// hand values on constructed trajectories. The particle is a 1 kg body with 1e-12 m^2 of
// area: the jet's push (about 1e-8 m/s^2) leaves it on the drag-free parabola from the
// belt edge, x = v t, z = -g t^2 / 2 (v = 1.1 m/s, g = 9.81 m/s^2, start on the belt
// surface), so the "deflected" path is the undeflected one and every crossing is known in
// closed form. The containers are then placed on that parabola by hand. Tolerances: 1e-6 m
// and 1e-4 deg, far below the terms' scales (mm, deg) and above the event location's and
// RK4's rounding.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/adjust/objective.h"

namespace sorter::engine {
namespace {

constexpr double kG = 9.81;
constexpr double kV = 1.1;
constexpr double kDeg = std::numbers::pi / 180.0;

AdjustmentModel BallisticModel() {
  AdjustmentModel m;
  m.particles = {Particle2D{1.0, 1e-12}};
  m.particle_velocity = kV;
  m.start_height = 0.0;
  m.physics.gravity = kG;
  // RK4 is exact on a parabola; the seed's forward Euler at 1e-4 s (the default) puts the
  // crossing 6.3 um and 0.0011 deg off the closed form (it integrates inside the jet's
  // region, where this particle spends ~0.05 s).
  m.integration.integrator = Integrator::kRungeKutta4;
  m.integration.time_step = 1e-4;
  m.nozzle.x = 0.010;  // default height -0.0185 m and angle 29.6 deg
  m.accept.z = -0.30;  // far below the reject box: no accept-gap shortfall
  return m;
}

Eigen::Vector2d PathAt(double t) { return {kV * t, -0.5 * kG * t * t}; }
Eigen::Vector2d PathVelocity(double t) { return {kV, -kG * t}; }

// Reject container whose opening's centre lies on the parabola at time t, turned by
// `turn_deg` from square to the path (positive: alpha larger) and slid `slide` (m) along
// the opening (positive: P0 moves away from the path, which crosses `slide` past the centre
// toward P1).
// Square to the path: along = (g t, v)/|V| = (-cos alpha, sin alpha), so
// alpha = atan2(v, -g t); at t = 0.1 s: 131.727 deg.
RejectContainerPlacement RejectOnPath(double t, double turn_deg, double slide) {
  RejectContainerPlacement r;
  const Eigen::Vector2d v = PathVelocity(t);
  r.opening_angle_deg = std::atan2(v.x(), v.y()) / kDeg + turn_deg;
  const double a = r.opening_angle_deg * kDeg;
  const Eigen::Vector2d along(-std::cos(a), std::sin(a));
  const Eigen::Vector2d p0 = PathAt(t) - (0.5 * r.opening_length + slide) * along;
  r.x = p0.x();
  r.z = p0.y();
  return r;
}

// Signed distance of p to the reject box (rectangle P0, along l_c, inward depth), by hand
// in the box's own coordinates: negative inside.
double HandSignedDistance(const Eigen::Vector2d& p, const RejectContainerPlacement& r) {
  const double a = r.opening_angle_deg * kDeg;
  const Eigen::Vector2d along(-std::cos(a), std::sin(a)), inward(std::sin(a), std::cos(a));
  const Eigen::Vector2d q = p - Eigen::Vector2d(r.x, r.z);
  const double u = q.dot(along), w = q.dot(inward);
  if (u > 0.0 && u < r.opening_length && w > 0.0 && w < r.depth)
    return -std::min({u, r.opening_length - u, w, r.depth - w});
  const double du = std::max({0.0, -u, u - r.opening_length}), dw = std::max({0.0, -w, w - r.depth});
  return std::hypot(du, dw);
}

// The nearest the undeflected path comes to the box on the objective's 33 samples, from
// the belt edge to the accept opening's height.
double HandNearest(const AdjustmentModel& m, const RejectContainerPlacement& r) {
  const double t_accept = std::sqrt(2.0 * (m.start_height - m.accept.z) / kG);
  double nearest = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 32; ++i) nearest = std::min(nearest, HandSignedDistance(PathAt(t_accept * i / 32.0), r));
  return nearest;
}

TEST(ObjectiveTerms, DistanceToTheOutletIsWhereTheUndeflectedPathCrossesTheJetAxis) {
  // Axis z = z_n + (x - x_n) tan(beta), path z = -g x^2 / (2 v^2):
  //   g/(2 v^2) x^2 + tan(beta) x + z_n - x_n tan(beta) = 0
  // with x_n = 0.010, z_n = -0.0185, beta = 29.6 deg: x = 0.0342131 m, and the distance
  // from the outlet s = (x - x_n) / cos(beta) = 0.0278473 m; term I = |s - 0.03|.
  AdjustmentModel m = BallisticModel();
  m.reject = RejectOnPath(0.1, 0.0, 0.0);
  const double a = kG / (2.0 * kV * kV), tb = std::tan(29.6 * kDeg);
  const double x = (-tb + std::sqrt(tb * tb - 4.0 * a * (-0.0185 - 0.010 * tb))) / (2.0 * a);
  const double s = (x - 0.010) / std::cos(29.6 * kDeg);
  EXPECT_NEAR(s, 0.0278473, 1e-7);
  const PlacedSorter p = PlaceSorter(m, {});
  ASSERT_TRUE(p.crosses_axis);
  ASSERT_TRUE(p.reaches_jet);
  EXPECT_NEAR(p.axis_distance, s, 1e-12);
  const Evaluation e = EvaluateGeometry(m, p);
  EXPECT_NEAR(e.term_distance, 0.03 - s, 1e-12);
  // The undeflected path at the accept opening's height: t = sqrt(2 * 0.30 / g).
  EXPECT_NEAR(p.accept_x, kV * std::sqrt(0.6 / kG), 1e-12);
}

TEST(ObjectiveTerms, ACrossingAtTheOpeningsCentreSquareToThePathScoresZero) {
  AdjustmentModel m = BallisticModel();
  m.reject = RejectOnPath(0.1, 0.0, 0.0);
  EXPECT_NEAR(m.reject.opening_angle_deg, 131.727160, 1e-6);
  const PlacedSorter p = PlaceSorter(m, {});
  const std::vector<FlightResult> f = FlyAll(m, p, nullptr);
  ASSERT_EQ(f.size(), 1u);
  ASSERT_TRUE(f[0].crossed_opening_line);
  EXPECT_NEAR(f[0].time, 0.1, 1e-6);
  EXPECT_NEAR(f[0].opening_coordinate, 0.0293, 1e-6);  // II = l_c / 2
  EXPECT_NEAR(f[0].crossing_angle_deg, 90.0, 1e-4);    // III
  const Evaluation e = EvaluateGeometry(m, p);
  EXPECT_EQ(e.crossed, 1);
  EXPECT_NEAR(e.term_crossing, 0.0, 1e-6);
  EXPECT_NEAR(e.term_angle, 0.0, 1e-4);
}

TEST(ObjectiveTerms, AnOffCentreSlantedCrossingScoresItsOffsetAndAngle) {
  // The opening slid 5 mm back along itself and turned 12 deg about the crossing point: II
  // is l_c/2 + 5 mm, III is 90 -+ 12 deg.
  AdjustmentModel m = BallisticModel();
  m.reject = RejectOnPath(0.1, 12.0, 0.005);
  const PlacedSorter p = PlaceSorter(m, {});
  const std::vector<FlightResult> f = FlyAll(m, p, nullptr);
  ASSERT_TRUE(f[0].crossed_opening_line);
  EXPECT_NEAR(f[0].opening_coordinate, 0.0293 + 0.005, 1e-6);
  EXPECT_NEAR(std::abs(f[0].crossing_angle_deg - 90.0), 12.0, 1e-4);
  const Evaluation e = EvaluateGeometry(m, p);
  EXPECT_NEAR(e.term_crossing, 0.005, 1e-6);
  EXPECT_NEAR(e.term_angle, 12.0, 1e-4);
  // The whole objective by hand: n w1 |I - 3 cm| + w2 |II - l_c/2| + w3 |III - 90| plus
  // the penalty of a box that sits on the undeflected path (it does here: the path runs
  // through it), infeasible + infeasible_per_metre (clearance - nearest).
  const double nearest = HandNearest(m, m.reject);
  EXPECT_LT(nearest, 0.0);
  EXPECT_NEAR(p.violation, m.clearance - nearest, 1e-12);
  const double hand_penalty = m.penalties.infeasible + m.penalties.infeasible_per_metre * (m.clearance - nearest);
  EXPECT_NEAR(e.penalty, hand_penalty, 1e-9);
  const double hand = m.weights.distance * e.term_distance + m.weights.crossing * 0.005 + m.weights.angle * 12.0 +
                      hand_penalty;
  EXPECT_NEAR(e.objective, hand, 1e-4 * m.weights.angle + 1e-6 * m.weights.crossing + 1e-9);
}

TEST(ObjectiveTerms, ActivationDurationCostsWeightTimesDurationPerParticle) {
  // O.2 on the crossing-at-centre geometry: the path is inside the margin window, so the
  // objective is n w4 Delta t alone (no window miss), whatever the geometry's penalties.
  AdjustmentModel m = BallisticModel();
  m.reject = RejectOnPath(0.1, 0.0, 0.0);
  const PlacedSorter p = PlaceSorter(m, {});
  const Evaluation e = EvaluateTiming(m, p, Timing{4.4e-3, 0.0});
  EXPECT_EQ(e.in_window, 1);
  EXPECT_EQ(e.term_duration, 4.4e-3);
  EXPECT_EQ(e.penalty, 0.0);
  EXPECT_NEAR(e.objective, 1.0 * (1.0 / 0.01) * 4.4e-3, 1e-15);  // 0.44
  // Two particles cost twice.
  m.particles.push_back(m.particles[0]);
  EXPECT_NEAR(EvaluateTiming(m, p, Timing{4.4e-3, 0.0}).objective, 0.88, 1e-15);
}

TEST(ObjectiveTerms, ARejectBoxOnTheUndeflectedPathIsPenalisedByItsDepthPlusClearance) {
  // The box straddles the path (the crossing-at-centre placement): the deepest sampled
  // point lies inside, nearest < 0, and the shortfall is clearance - nearest. Moved 8 cm
  // upstream and up along its inward normal's opposite it clears the path: no penalty.
  AdjustmentModel m = BallisticModel();
  m.reject = RejectOnPath(0.1, 0.0, 0.0);
  const PlacedSorter on = PlaceSorter(m, {});
  EXPECT_NEAR(on.violation, m.clearance - HandNearest(m, m.reject), 1e-12);
  EXPECT_GT(on.violation, m.clearance);
  m.reject.x = 0.25;
  m.reject.z = 0.05;  // above and downstream of the whole path: box spans z >= 0.05
  m.reject.opening_angle_deg = 60.4;
  ASSERT_GT(HandNearest(m, m.reject), m.clearance);
  EXPECT_EQ(PlaceSorter(m, {}).violation, 0.0);
}

TEST(ObjectiveTerms, ARejectBoxInsideTheAcceptContainerIsPenalisedByTheClearance) {
  // A 1 cm x 1 cm reject box placed 2 cm inside the accept container (below its opening,
  // beside where the path enters): QuadGap = 0, so the shortfall is the whole clearance,
  // while the path itself stays more than the clearance away from the box.
  AdjustmentModel m = BallisticModel();
  const double accept_x = kV * std::sqrt(0.6 / kG);
  m.reject.opening_length = 0.01;
  m.reject.depth = 0.01;
  m.reject.opening_angle_deg = 60.4;
  m.reject.x = accept_x + 0.02;
  m.reject.z = m.accept.z - 0.02;
  ASSERT_GT(HandNearest(m, m.reject), m.clearance);
  const PlacedSorter p = PlaceSorter(m, {});
  EXPECT_NEAR(p.accept_x, accept_x, 1e-12);
  EXPECT_NEAR(p.violation, m.clearance, 1e-15);
  const Evaluation e = EvaluateGeometry(m, p);
  const std::vector<FlightResult> f = FlyAll(m, p, nullptr);
  const double misses = f[0].crossed_opening_line ? 0.0 : m.penalties.miss;
  EXPECT_NEAR(e.penalty, m.penalties.infeasible + m.penalties.infeasible_per_metre * m.clearance + misses, 1e-9);
}

}  // namespace
}  // namespace sorter::engine
