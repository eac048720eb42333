// The scene run against exact results (rebound ratio = COR, sliding acceleration) and
// its refusals of bad scenes.
#include "engine/dem/scene/scene_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/dem/scene/scene_shapes.h"

namespace sorter::engine::dem {
namespace {

constexpr double kG = 9.81;
constexpr double kRadius = 0.005;

SceneShapeConfig Sphere(const std::string& material = "P") {
  SceneShapeConfig s;
  s.material = material;
  s.density = 2500.0;
  s.spheres.name = "ball";
  s.spheres.offsets = {Eigen::Vector3d::Zero()};
  s.spheres.radii = {kRadius};
  return s;
}

geometry::Plate Floor(double half = 0.2) {
  geometry::WallProperties w;
  w.name = "floor";
  w.material = "W";
  return geometry::MakePlate(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), half, half,
                             geometry::PlateSides::kOneSided, w);
}

SceneRunConfig BaseScene(double restitution, double friction) {
  SceneRunConfig c;
  c.dem.pairs.Set("P", "P", {restitution, friction, 0.0});
  c.dem.pairs.Set("P", "W", {restitution, friction, 0.0});
  c.gravity = Eigen::Vector3d(0, 0, -kG);
  c.shapes = {Sphere()};
  c.plates = {Floor()};
  c.duration = 0.01;
  c.sample_interval = 0.001;
  return c;
}

SceneParticleConfig At(const Eigen::Vector3d& p, const Eigen::Vector3d& v = Eigen::Vector3d::Zero()) {
  SceneParticleConfig q;
  q.position = p;
  q.velocity = v;
  return q;
}

// Drop from rest 0.1 m above the plate; after the bounce the flight is ballistic, so the
// rebound speed at contact height follows from the final state by energy conservation.
// With the corrected normal model the ratio is the COR; 500 steps per contact make the
// in-step start of the contact irrelevant (PHYSICS.md §3); gravity during the 0.5 ms
// contact shifts it by about 0.1 %. Tolerance 1 %.
TEST(SceneRunTest, DropReboundRatioIsTheRestitution) {
  for (double e : {0.3, 0.7}) {
    SceneRunConfig c = BaseScene(e, 0.3);
    c.dem.time_step = 1e-6;
    const double gap = 0.1;
    c.particles = {At({0, 0, kRadius + gap})};
    c.duration = 0.2;
    c.sample_interval = 0.01;
    SceneRunResult r;
    ASSERT_TRUE(RunScene(c, NullObserver(), &r).ok());
    ASSERT_EQ(r.particles.size(), 1u);
    const SceneParticleState& p = r.particles[0];
    ASSERT_GT(p.position.z(), kRadius + 1e-3) << "still in flight after the bounce";
    const double v_in = std::sqrt(2 * kG * gap);
    const double v_out = std::sqrt(p.velocity.z() * p.velocity.z() + 2 * kG * (p.position.z() - kRadius));
    EXPECT_NEAR(v_out / v_in, e, 0.01 * e) << "e = " << e;
    EXPECT_EQ(r.steps, 200000);
    EXPECT_NEAR(r.simulated_time, 0.2, 1e-9);
    EXPECT_EQ(r.samples.size(), 21u);
    EXPECT_GT(r.samples.front().potential_energy, r.samples.back().potential_energy);
  }
}

// A sphere slides (does not roll) down a 30 deg incline when tan 30 > 3.5 mu: its centre
// accelerates at g (sin - mu cos) whatever it does about its axis.
TEST(SceneRunTest, InclineSlideAcceleration) {
  const double theta = 30.0 * std::numbers::pi / 180.0, mu = 0.1;
  SceneRunConfig c = BaseScene(0.3, mu);
  const Eigen::Vector3d down(std::cos(theta), 0, -std::sin(theta));
  geometry::WallProperties w;
  w.name = "incline";
  w.material = "W";
  c.plates = {geometry::MakePlate(Eigen::Vector3d::Zero(), down, Eigen::Vector3d::UnitY(), 0.15, 0.05,
                                  geometry::PlateSides::kOneSided, w)};
  const Eigen::Vector3d normal = c.plates[0].Normal();
  const Eigen::Vector3d start = -0.1 * down + (kRadius + 1e-7) * normal;
  c.particles = {At(start)};
  c.duration = 0.2;
  SceneRunResult r;
  ASSERT_TRUE(RunScene(c, NullObserver(), &r).ok());
  ASSERT_EQ(r.particles.size(), 1u);
  const double a = kG * (std::sin(theta) - mu * std::cos(theta));
  const double T = r.simulated_time;
  EXPECT_NEAR(r.particles[0].velocity.dot(down) / T, a, 0.01 * a);
  EXPECT_NEAR((r.particles[0].position - start).dot(down), 0.5 * a * T * T, 0.01 * 0.5 * a * T * T);
  EXPECT_NEAR(r.particles[0].velocity.dot(normal), 0.0, 1e-3) << "stays on the plate";
  EXPECT_EQ(r.samples.back().contact_count, 1);
}

TEST(SceneRunTest, RefusesTooLargeStepNamingTheSafeStep) {
  SceneRunConfig c = BaseScene(0.5, 0.3);
  c.dem.time_step = 1e-4;
  c.particles = {At({0, 0, 0.05})};
  const EngineError e = CheckScene(c);
  EXPECT_EQ(e.kind, EngineErrorKind::kNumerical);
  EXPECT_NE(e.message.find("at most 2.5e-05 s"), std::string::npos) << e.message;
}

TEST(SceneRunTest, RefusesOverlappingParticlesNamingTheParticle) {
  SceneRunConfig c = BaseScene(0.5, 0.3);
  c.particles = {At({0, 0, 0.05}), At({0.009, 0, 0.05})};
  const EngineError e = CheckScene(c);
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_NE(e.message.find("scene.particles[1]"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("overlaps clump 0"), std::string::npos) << e.message;
  c.particles = {At({0, 0, 0.004})};
  EXPECT_NE(CheckScene(c).message.find("overlaps wall 'floor'"), std::string::npos);
  c.particles = {At({0, 0, 0.05}), At({0.0101, 0, 0.05})};
  EXPECT_TRUE(CheckScene(c).ok()) << CheckScene(c).message;
}

TEST(SceneRunTest, RefusesMissingMaterialPair) {
  SceneRunConfig c;
  c.dem.pairs.Set("P", "P", {0.5, 0.3, 0.0});
  c.shapes = {Sphere()};
  c.plates = {Floor()};
  c.particles = {At({0, 0, 0.05})};
  c.duration = 0.01;
  c.sample_interval = 0.001;
  const EngineError e = CheckScene(c);
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_NE(e.message.find("W"), std::string::npos) << e.message;
  c.dem.pairs.Set("W", "P", {0.5, 0.3, 0.0});
  EXPECT_TRUE(CheckScene(c).ok()) << CheckScene(c).message;
}

TEST(SceneRunTest, LibraryTemplates) {
  ClumpTemplate t;
  double density = 0;
  EXPECT_EQ(ResolveLibraryTemplate("brick:brick_c0_s0", &t, &density), "");
  EXPECT_EQ(t.sphere_count(), 4);
  EXPECT_DOUBLE_EQ(density, 2541.0);
  EXPECT_NE(ResolveLibraryTemplate("brick:nope", &t, &density).find("unknown template 'nope'"), std::string::npos);
  EXPECT_NE(ResolveLibraryTemplate("marble:x", &t, &density).find("built-in: brick"), std::string::npos);
  EXPECT_NE(ResolveLibraryTemplate("brick_c0_s0", &t, &density).find("<library>:<template>"), std::string::npos);
}

// Orientation is reported in the frame the spheres were given in: a clump that does not
// spin comes back with the orientation it started with, though its body frame (the
// principal frame) differs.
TEST(SceneRunTest, OrientationInTheGivenFrame) {
  SceneRunConfig c = BaseScene(0.5, 0.3);
  c.plates.clear();
  c.gravity = Eigen::Vector3d::Zero();
  SceneShapeConfig dumbbell = Sphere();
  dumbbell.spheres.offsets = {Eigen::Vector3d(0.01, 0.0, 0.0), Eigen::Vector3d(0.0, 0.005, 0.0)};
  dumbbell.spheres.radii = {0.004, 0.003};
  c.shapes = {dumbbell};
  SceneParticleConfig p = At({0, 0, 0.1}, {0.1, 0, 0});
  p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  c.particles = {p};
  SceneRunResult r;
  ASSERT_TRUE(RunScene(c, NullObserver(), &r).ok());
  EXPECT_LT(r.particles[0].orientation.angularDistance(p.orientation), 1e-9);
  EXPECT_NEAR(r.particles[0].position.x(), 0.001, 1e-9);
}

TEST(SceneRunTest, DomainRemovesLeavers) {
  SceneRunConfig c = BaseScene(0.5, 0.3);
  c.plates.clear();
  c.domain.min = Eigen::Vector3d(-1, -1, -1);
  c.domain.max = Eigen::Vector3d(1, 1, 1);
  c.particles = {At({0, 0, 0.5}), At({0.5, 0, 0.5}, {100, 0, 0})};
  c.duration = 0.02;
  SceneRunResult r;
  ASSERT_TRUE(RunScene(c, NullObserver(), &r).ok());
  ASSERT_EQ(r.removed.size(), 1u);
  EXPECT_EQ(r.removed[0].id, 1u);
  EXPECT_NEAR(r.removed[0].time, 0.005, 2e-5);
  ASSERT_EQ(r.particles.size(), 1u);
  EXPECT_EQ(r.samples.back().clump_count, 1);
}

class CountingSink : public SnapshotSink {
 public:
  EngineError Begin(const std::vector<std::string>& names) override {
    materials = names;
    return EngineError::Ok();
  }
  EngineError Write(const ParticleSnapshot& f) override {
    times.push_back(f.time);
    spheres = f.centre.size();
    return EngineError::Ok();
  }
  std::vector<std::string> materials;
  std::vector<double> times;
  size_t spheres = 0;
};

TEST(SceneRunTest, SnapshotsEveryIntervalAndAtTheEnd) {
  SceneRunConfig c = BaseScene(0.5, 0.3);
  c.particles = {At({0, 0, 0.05}), At({0.05, 0, 0.05})};
  c.duration = 0.0105;
  c.snapshot_interval = 0.005;
  CountingSink sink;
  c.snapshots = &sink;
  SceneRunResult r;
  ASSERT_TRUE(RunScene(c, NullObserver(), &r).ok());
  EXPECT_EQ(sink.materials, (std::vector<std::string>{"P", "W"}));
  ASSERT_EQ(sink.times.size(), 4u);  // 0, 0.005, 0.01, end
  EXPECT_NEAR(sink.times[1], 0.005, 1e-12);
  EXPECT_NEAR(sink.times[3], 0.0105, 1e-12);
  EXPECT_EQ(sink.spheres, 2u);
  EXPECT_EQ(r.snapshot_frames, 4);
}

class StopAtOnce : public RunObserver {
 public:
  bool ShouldStop() override { return true; }
};

TEST(SceneRunTest, StopsWhenAsked) {
  SceneRunConfig c = BaseScene(0.5, 0.3);
  c.particles = {At({0, 0, 0.05})};
  c.duration = 1.0;
  StopAtOnce stop;
  SceneRunResult r;
  EXPECT_EQ(RunScene(c, stop, &r).kind, EngineErrorKind::kCancelled);
}

// A box pour: 27 spheres dropped in a lattice into an open box come to rest inside it.
TEST(SceneRunTest, BoxPourSettles) {
  SceneRunConfig c = BaseScene(0.3, 0.5);
  c.plates.clear();
  geometry::BoxSpec box;
  box.half_extents = Eigen::Vector3d(0.02, 0.02, 0.03);
  box.centre = Eigen::Vector3d(0, 0, 0.03);
  box.open_top = true;
  box.properties.name = "bin";
  box.properties.material = "W";
  c.boxes = {box};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c.particles.push_back(At({0.012 * (i - 1) + 0.001 * k, 0.012 * (j - 1), 0.01 + 0.012 * k}));
  c.duration = 0.6;
  c.sample_interval = 0.05;
  SceneRunResult r;
  ASSERT_TRUE(RunScene(c, NullObserver(), &r).ok());
  ASSERT_EQ(r.particles.size(), 27u);
  for (const SceneParticleState& p : r.particles) {
    EXPECT_LT(p.position.head<2>().cwiseAbs().maxCoeff(), 0.02 - kRadius + 1e-4);
    EXPECT_GT(p.position.z(), kRadius - 1e-4);
  }
  EXPECT_LT(r.samples.back().kinetic_energy, 1e-3 * (r.samples.front().potential_energy - r.samples.back().potential_energy));
  EXPECT_GE(r.samples.back().contact_count, 27);
}

}  // namespace
}  // namespace sorter::engine::dem
