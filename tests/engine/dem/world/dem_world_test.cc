// Whole-world DEM validation against exact results (issue "DEM engine", Must show): a
// bounce's restitution, sliding and rolling on an incline, a particle carried to belt
// speed, energy conservation without dissipation, a settled bed at rest, bad input.
#include "engine/dem/world/dem_world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "engine/geometry/plate.h"
#include "tests/engine/dem/world/box_plates.h"

namespace sorter::engine::dem {
namespace {

constexpr double kRadius = 2.25e-3;   // m, a 4.5 mm sphere
constexpr double kDensity = 2541.0;   // kg/m^3, brick

geometry::Plate Floor(double tilt_deg, const Eigen::Vector3d& surface_velocity = Eigen::Vector3d::Zero(),
                      double half = 0.5) {
  const double t = tilt_deg * std::numbers::pi / 180.0;
  geometry::WallProperties props;
  props.id = geometry::WallId{0};
  props.name = "floor";
  props.material = "W";
  props.surface_velocity = surface_velocity;
  // u points downhill (+x, down), v along y: the normal u x v points up.
  return geometry::MakePlate(Eigen::Vector3d::Zero(), {std::cos(t), 0.0, -std::sin(t)}, {0.0, 1.0, 0.0}, half, half,
                             geometry::PlateSides::kOneSided, props);
}

DemModelConfig Config(double e, double mu, double mu_r, double dt) {
  DemModelConfig c;
  c.materials = {"P", "W"};
  c.shapes = {SingleSphere(kRadius, kDensity, 0)};
  c.pairs.Set("P", "P", {e, mu, mu_r});
  c.pairs.Set("P", "W", {e, mu, mu_r});
  c.time_step = dt;
  return c;
}

// Accelerations on an incline of angle theta: sliding (mu below 2/7 tan theta) and
// rolling without slipping (mu above it).
double DownhillAcceleration(double theta_deg, double mu, double mu_r = 0.0) {
  DemModelConfig c = Config(0.5, mu, mu_r, 1e-5);
  c.walls.plates = {Floor(theta_deg)};
  DemModel model;
  EXPECT_TRUE(DemModel::Build(c, &model).ok());
  DemWorld world(model);
  const Eigen::Vector3d n = c.walls.plates[0].Normal();
  EXPECT_TRUE(world.AddClump(0, (kRadius * (1.0 + 1e-6)) * n, Eigen::Vector3d::Zero(),
                             Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()).ok());
  const Eigen::Vector3d downhill = c.walls.plates[0].u_axis;
  // Let the normal contact settle (a few contact times), then time the speed-up.
  for (int k = 0; k < 2000; ++k) EXPECT_TRUE(world.Step().ok());
  const double v1 = world.state().velocity[0].dot(downhill), t1 = world.state().time;
  for (int k = 0; k < 10000; ++k) EXPECT_TRUE(world.Step().ok());
  const double v2 = world.state().velocity[0].dot(downhill), t2 = world.state().time;
  return (v2 - v1) / (t2 - t1);
}

TEST(DemWorld, SlidesDownAnInclineAtGSinMinusMuCos) {
  const double theta = 30.0 * std::numbers::pi / 180.0, mu = 0.1;  // 0.1 < 2/7 tan 30 = 0.165
  EXPECT_NEAR(DownhillAcceleration(30.0, mu) / (9.81 * (std::sin(theta) - mu * std::cos(theta))), 1.0, 0.01);
}

TEST(DemWorld, RollsWithoutSlippingAtFiveSeventhsGSin) {
  const double theta = 20.0 * std::numbers::pi / 180.0;
  EXPECT_NEAR(DownhillAcceleration(20.0, 0.9) / (5.0 / 7.0 * 9.81 * std::sin(theta)), 1.0, 0.01);
}

// A sphere dropped at 0.5 m/s on a floor without gravity, at 2.5e-7 s: its rebound speed
// over the approach speed, and the steps from first overlap to separation.
struct Bounce {
  double restitution = 0.0;
  int contact_steps = 0;
};
Bounce BounceOnAFloor(double e, const std::string& normal = "linear_spring_dashpot",
                      const std::string& tangential = "coulomb_spring") {
  DemModelConfig c = Config(e, 0.0, 0.0, 2.5e-7);
  c.contact_models.normal = normal;
  c.contact_models.tangential = tangential;
  c.gravity.setZero();
  c.walls.plates = {Floor(0.0)};
  DemModel model;
  Bounce b;
  if (!DemModel::Build(c, &model).ok()) return b;
  DemWorld world(model);
  EXPECT_TRUE(world.AddClump(0, {0, 0, kRadius + 1e-5}, {0, 0, -0.5}, Eigen::Quaterniond::Identity(),
                             Eigen::Vector3d::Zero()).ok());
  for (int k = 0; k < 8000 && world.contact_count() == 0; ++k) EXPECT_TRUE(world.Step().ok());
  while (world.contact_count() > 0 && b.contact_steps < 100000) {
    EXPECT_TRUE(world.Step().ok());
    ++b.contact_steps;
  }
  b.restitution = world.state().velocity[0].z() / 0.5;
  return b;
}

TEST(DemWorld, BounceOnAWallHasTheRequestedRestitution) {
  // 2000 steps per contact, so the onset within a step does not matter (PHYSICS.md §3:
  // its error falls as 1/steps and is ~8 % for e = 0.1 at the seed's 50).
  for (double e : {0.1, 0.5, 0.9}) EXPECT_NEAR(BounceOnAFloor(e).restitution, e, 0.005 * e) << "e = " << e;
}

// The same bounce with Hertz-Mindlin through the world (its general path): the corrected
// damping gives the requested COR, and the elastic contact (e = 1, where the overlap and the
// force end together) lasts Hertz's t_c = 2.9433 delta_max / v0 with
// delta_max = (15 m v0^2 / (16 E* sqrt(r)))^(2/5) against the wall (m* = m, R* = r). The
// default E = 5e7 Pa on both materials: E* = E / (2 (1 - nu^2)). Tolerance 0.5 % as above
// (>= 1000 steps per contact).
TEST(DemWorld, HertzBounceOnAWallHasTheRequestedRestitutionAndHertzsContactTime) {
  for (double e : {0.3, 0.8}) {
    EXPECT_NEAR(BounceOnAFloor(e, "hertz_mindlin", "mindlin_no_slip").restitution, e, 0.005 * e) << "e = " << e;
  }
  const Bounce elastic = BounceOnAFloor(1.0, "hertz_mindlin", "mindlin_no_slip");
  EXPECT_NEAR(elastic.restitution, 1.0, 0.005);
  const double m = SingleSphere(kRadius, kDensity, 0).mass, e_star = 5e7 / (2.0 * (1.0 - 0.25 * 0.25));
  const double d_max = std::pow(15.0 * m * 0.25 / (16.0 * e_star * std::sqrt(kRadius)), 0.4);
  EXPECT_NEAR(elastic.contact_steps * 2.5e-7 / (2.9433 * d_max / 0.5), 1.0, 5e-3);
}

TEST(DemModel, RefusesAStepTooLargeForTheShortestHertzContactNamingIt) {
  DemModelConfig c = Config(0.5, 0.5, 0.0, 1e-4);
  c.contact_models.normal = "hertz_mindlin";
  c.walls.plates = {Floor(0.0)};
  DemModel model;
  const EngineError e = DemModel::Build(c, &model);
  EXPECT_EQ(e.kind, EngineErrorKind::kNumerical);
  EXPECT_NE(e.message.find("shortest Hertz contact, shapes 'sphere' and 'sphere'"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("dem.hertz_check_speed = 3 m/s"), std::string::npos) << e.message;
  c.elasticity = {{"Q", 1e8, 0.3}};
  c.time_step = 1e-6;
  EXPECT_NE(DemModel::Build(c, &model).message.find("dem.elasticity: unknown material 'Q'"), std::string::npos);
}

TEST(DemWorld, EnergyIsConservedWithoutDissipation) {
  // e = 1, no friction: a sphere bouncing on the floor under gravity and two spheres
  // colliding; total energy to 1e-4 over 10^4 steps.
  DemModelConfig c = Config(1.0, 0.0, 0.0, 1e-5);
  c.walls.plates = {Floor(0.0)};
  DemModel model;
  ASSERT_TRUE(DemModel::Build(c, &model).ok());
  DemWorld world(model);
  ASSERT_TRUE(world.AddClump(0, {0, 0, kRadius + 2e-3}, {0.1, 0, 0}, Eigen::Quaterniond::Identity(),
                             Eigen::Vector3d::Zero()).ok());
  ASSERT_TRUE(world.AddClump(0, {0.02, 0, kRadius + 3e-3}, {-0.4, 0, 0}, Eigen::Quaterniond::Identity(),
                             Eigen::Vector3d::Zero()).ok());
  const double e0 = world.KineticEnergy() + world.PotentialEnergy();
  long long contacts = 0;
  for (int k = 0; k < 10000; ++k) {
    ASSERT_TRUE(world.Step().ok());
    contacts += world.contact_count();
  }
  EXPECT_GT(contacts, 100);  // the spheres did bounce and collide
  // Measured between contacts: the spring's stored energy is not in KE + PE.
  while (world.contact_count() > 0) ASSERT_TRUE(world.Step().ok());
  EXPECT_NEAR((world.KineticEnergy() + world.PotentialEnergy()) / e0, 1.0, 1e-4);
}

// A sphere dropped on a belt moving at V: friction drives the contact point to belt
// speed, after which it rolls; angular momentum about the contact line is conserved
// through the sliding phase, so it rolls at exactly v = V / (1 + m r^2 / I) = 2/7 V.
double SpeedOnBelt(double belt, double mu_r, int steps) {
  DemModelConfig c = Config(0.3, 0.56, mu_r, 1e-5);
  c.walls.plates = {Floor(0.0, {belt, 0, 0}, 50.0)};
  DemModel model;
  EXPECT_TRUE(DemModel::Build(c, &model).ok());
  DemWorld world(model);
  EXPECT_TRUE(world.AddClump(0, {0, 0, kRadius + 1e-3}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(),
                             Eigen::Vector3d::Zero()).ok());
  for (int k = 0; k < steps; ++k) EXPECT_TRUE(world.Step().ok());
  return world.state().velocity[0].x();
}

TEST(DemWorld, ASphereDroppedOnTheBeltRollsAtTwoSeventhsOfItsSpeed) {
  EXPECT_NEAR(SpeedOnBelt(1.5, 0.0, 30000) / (2.0 / 7.0 * 1.5), 1.0, 0.01);
}

TEST(DemWorld, RollingResistanceBringsItToBeltSpeed) {
  // Under the no-slip constraint the spin falls at mu_r g / (1.4 r): about 3 s here with
  // mu_r = 0.05 (the seed's 0.0058 would take 25 s).
  EXPECT_NEAR(SpeedOnBelt(1.5, 0.05, 400000) / 1.5, 1.0, 0.01);
}

using test_scenes::Box;

struct BedRun {
  std::vector<double> kinetic;  // after settling, every 100 steps
  std::vector<Eigen::Vector3d> final_positions;
};

BedRun SettleBed(int settle_steps, int steps_after, int threads = 1) {
  DemModelConfig c = Config(0.2, 0.5, 0.012, 1e-5);  // seed-like COR, friction, rolling friction
  c.walls.plates = Box(0.012);
  DemModel model;
  EXPECT_TRUE(DemModel::Build(c, &model).ok());
  DemWorld world(model, threads);
  int placed = 0;
  for (int layer = 0; layer < 3; ++layer) {
    for (int ix = 0; ix < 4; ++ix) {
      for (int iy = 0; iy < 4; ++iy) {
        const Eigen::Vector3d p(-0.0075 + 0.005 * ix + 0.0004 * layer, -0.0075 + 0.005 * iy, 0.004 + 0.0052 * layer);
        placed += world.AddClump(0, p, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(),
                                 Eigen::Vector3d::Zero()).ok();
      }
    }
  }
  EXPECT_EQ(placed, 48);
  for (int k = 0; k < settle_steps; ++k) EXPECT_TRUE(world.Step().ok());
  BedRun run;
  for (int k = 0; k < steps_after; ++k) {
    EXPECT_TRUE(world.Step().ok());
    if (k % 100 == 0) run.kinetic.push_back(world.KineticEnergy());
  }
  run.final_positions = world.state().position;
  return run;
}

TEST(DemWorld, ASettledBedStaysAtRestWithRollingFriction) {
  const BedRun run = SettleBed(60000, 20000);
  // The bed's weight is about 48 * 1.2e-4 kg * 9.81 m/s^2 ~ 0.06 N; "at rest" means the
  // kinetic energy is negligible against m g r ~ 1e-6 J per particle and never grows.
  const double start = run.kinetic.front();
  EXPECT_LT(start, 1e-9);
  for (double ke : run.kinetic) EXPECT_LE(ke, start * (1.0 + 1e-3) + 1e-15);
  EXPECT_LE(run.kinetic.back(), start);
}

TEST(DemWorld, SameSceneSameBitsEveryRun) {
  // Mid-pour, while everything moves and collides; for one and for two threads.
  for (int threads : {1, 2}) {
    const BedRun a = SettleBed(8000, 100, threads), b = SettleBed(8000, 100, threads);
    ASSERT_EQ(a.final_positions.size(), b.final_positions.size());
    for (size_t k = 0; k < a.final_positions.size(); ++k) EXPECT_EQ(a.final_positions[k], b.final_positions[k]);
  }
}

// A scene big enough that the contact stage really runs on two threads (a step uses
// min(threads, spheres / kSpheresPerThread) of them): a lattice of colliding spheres.
std::vector<Eigen::Vector3d> CollidingLattice(int threads, int steps, double* kinetic) {
  // Gravity (no walls: the lattice falls as a whole) makes the force sums start from
  // non-zero values, so a different summation order shows in the last bits.
  DemModelConfig c = Config(0.5, 0.5, 0.012, 1e-5);
  DemModel model;
  EXPECT_TRUE(DemModel::Build(c, &model).ok());
  DemWorld world(model, threads);
  const int side = 22;  // 10648 spheres > 2 * kSpheresPerThread
  static_assert(22 * 22 * 22 > 2 * DemWorld::kSpheresPerThread);
  const double pitch = 2.0 * kRadius * 1.02;
  for (int i = 0; i < side; ++i) {
    for (int j = 0; j < side; ++j) {
      for (int k = 0; k < side; ++k) {
        // Neighbours approach at up to 0.2 m/s: every sphere is in contact within 10 steps.
        const double sign = ((i + j + k) % 2 == 0) ? 1.0 : -1.0;
        const Eigen::Vector3d v = 0.1 * sign * Eigen::Vector3d(1.0, 0.5, -0.25);
        EXPECT_TRUE(world.AddClump(0, pitch * Eigen::Vector3d(i, j, k), v, Eigen::Quaterniond::Identity(),
                                   Eigen::Vector3d::Zero()).ok());
      }
    }
  }
  for (int s = 0; s < steps; ++s) EXPECT_TRUE(world.Step().ok());
  // Kinetic energy relative to the falling lattice: what the collisions act on.
  const auto& v = world.state().velocity;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& x : v) mean += x / static_cast<double>(v.size());
  *kinetic = 0.0;
  for (const auto& x : v) *kinetic += 0.5 * model.config().shapes[0].mass * (x - mean).squaredNorm();
  return world.state().position;
}

TEST(DemWorld, TwoThreadsOnALargeSceneSameBitsEveryRunAndTheSamePhysicsAsOne) {
  double ke_a = 0.0, ke_b = 0.0, ke_one = 0.0;
  const auto a = CollidingLattice(2, 600, &ke_a), b = CollidingLattice(2, 600, &ke_b);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k], b[k]) << "sphere " << k;
  // One thread sums the same forces in another order: round-off apart, not physics apart.
  const auto one = CollidingLattice(1, 600, &ke_one);
  double worst = 0.0;
  for (size_t k = 0; k < a.size(); ++k) worst = std::max(worst, (a[k] - one[k]).norm());
  std::printf("largest 1- vs 2-thread difference %.3g m, relative kinetic energy %.6g J\n", worst, ke_a);
  EXPECT_LT(worst, 1e-9) << "m";
  EXPECT_NEAR(ke_a, ke_one, 1e-9 * ke_one);
  // The spheres must have collided: e = 0.5 takes energy out of their relative motion.
  EXPECT_LT(ke_a, 0.9 * 0.5 * 10648 * SingleSphere(kRadius, kDensity, 0).mass * 0.1 * 0.1 * 1.3125);
}

TEST(DemModel, RefusesAStepTooLargeForTheContactNamingTheSafeStep) {
  DemModel model;
  const EngineError e = DemModel::Build(Config(0.5, 0.5, 0.0, 5e-5), &model);  // t_c / dt = 10 < 20
  EXPECT_EQ(e.kind, EngineErrorKind::kNumerical);
  EXPECT_NE(e.message.find("at most 2.5e-05 s"), std::string::npos) << e.message;
}

TEST(DemModel, RefusesAMissingMaterialPairNamingIt) {
  DemModelConfig c = Config(0.5, 0.5, 0.0, 1e-5);
  c.pairs = MaterialPairTable();
  c.pairs.Set("P", "P", {0.5, 0.5, 0.0});
  c.walls.plates = {Floor(0.0)};
  DemModel model;
  const EngineError e = DemModel::Build(c, &model);
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_NE(e.message.find("W"), std::string::npos) << e.message;
}

TEST(DemWorld, RefusesInitiallyOverlappingParticles) {
  DemModelConfig c = Config(0.5, 0.5, 0.0, 1e-5);
  c.walls.plates = {Floor(0.0)};
  DemModel model;
  ASSERT_TRUE(DemModel::Build(c, &model).ok());
  DemWorld world(model);
  ASSERT_TRUE(world.AddClump(0, {0, 0, 0.01}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()).ok());
  const EngineError e = world.AddClump(0, {0.003, 0, 0.01}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_NE(e.message.find("overlaps clump 0"), std::string::npos) << e.message;
  EXPECT_EQ(world.AddClump(0, {0.02, 0, 0.001}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()).kind,
            EngineErrorKind::kInvalidConfig);  // into the floor
  EXPECT_EQ(world.state().size(), 1u);
}

TEST(DemWorld, TwoSphereClumpLyingOnTheFloorComesToRest) {
  // A clump (two overlapping spheres) dropped flat: its spheres never interact with each
  // other, it settles on both, and its weight is carried by the floor.
  DemModelConfig c = Config(0.3, 0.5, 0.0, 1e-5);
  ClumpShape two;
  two.name = "pair";
  two.offsets = {{-1.5e-3, 0, 0}, {1.5e-3, 0, 0}};
  two.radii = {kRadius, kRadius};
  const ClumpShape one = SingleSphere(kRadius, kDensity, 0);
  two.mass = 1.8 * one.mass;  // about the union's; exactness is not the point here
  two.principal_moments = {0.4 * two.mass * kRadius * kRadius, two.mass * 3e-6, two.mass * 3e-6};
  c.shapes = {two};
  c.walls.plates = {Floor(0.0)};
  DemModel model;
  ASSERT_TRUE(DemModel::Build(c, &model).ok());
  DemWorld world(model);
  const EngineError added = world.AddClump(0, {0, 0, kRadius + 2e-3}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
  ASSERT_TRUE(added.ok()) << added.message;
  for (int k = 0; k < 50000; ++k) ASSERT_TRUE(world.Step().ok());
  EXPECT_LT(world.KineticEnergy(), 1e-12);
  EXPECT_NEAR(world.state().force[0].z(), 0.0, 1e-6 * two.mass * 9.81);  // floor carries the weight
  EXPECT_NEAR(world.state().position[0].z(), kRadius, 1e-4);
}

}  // namespace
}  // namespace sorter::engine::dem
