// The feed inlet against what it promises: the fed mass follows mass_flow * t within half
// a particle, each component's share within one particle, clumps inside the box and apart,
// the same seed the same feed, and a box too small for a clump defers instead of
// overlapping.
#include "engine/dem/transport/feed_inlet.h"

#include <gtest/gtest.h>

#include "engine/dem/transport/builtin_clump_libraries.h"
#include "engine/dem/transport/clump_shapes.h"

namespace sorter::engine::dem {
namespace {

struct Fixture {
  DemModel model;
  std::vector<FeedComponent> components;
  double largest_mass = 0.0;
};

Fixture MakeFixture() {
  Fixture f;
  DemModelConfig c;
  c.materials = {"B", "SB"};
  c.pairs = SeedMaterialPairTable();
  FeedComponent brick, slb;
  for (const auto& [name, component, material] :
       {std::tuple{"brick", &brick, 0}, std::tuple{"sand_lime_brick", &slb, 1}}) {
    ClumpLibrary lib;
    EXPECT_EQ(LoadBuiltinClumpLibrary(name, &lib), "");
    for (const ClumpTemplate& t : lib.templates) {
      component->shapes.push_back(static_cast<int>(c.shapes.size()));
      c.shapes.push_back(ShapeFromTemplate(t, lib.density, material));
      f.largest_mass = std::max(f.largest_mass, c.shapes.back().mass);
    }
  }
  brick.mass_fraction = 0.3;
  slb.mass_fraction = 0.7;
  f.components = {brick, slb};
  const EngineError e = DemModel::Build(c, &f.model);
  EXPECT_TRUE(e.ok()) << e.message;
  return f;
}

FeedInletConfig Config(const Fixture& f, uint64_t seed) {
  FeedInletConfig c;
  c.box = geometry::Aabb{Eigen::Vector3d(-0.64, 0.04, 0.17), Eigen::Vector3d(-0.54, 0.10, 0.40)};
  c.mass_flow = 0.5;
  c.components = f.components;
  c.seed = seed;
  return c;
}

// Feeds for `steps` insert stages of dt, keeping every emitted clump in place (nothing
// falls), which is the hardest case for finding room.
DemState Feed(FeedInlet& inlet, int steps, double dt, std::vector<double>* fed_after_step = nullptr) {
  DemState s;
  for (int k = 1; k <= steps; ++k) {
    s.time = k * dt;
    std::vector<NewClump> out;
    inlet.Emit(s, &out);
    for (const NewClump& c : out) {
      s.id.push_back(static_cast<uint32_t>(s.id.size()));
      s.shape.push_back(c.shape);
      s.position.push_back(c.position);
      s.velocity.push_back(c.velocity);
      s.orientation.push_back(c.orientation);
      s.body_rate.push_back(c.body_rate);
      s.force.push_back(Eigen::Vector3d::Zero());
      s.torque.push_back(Eigen::Vector3d::Zero());
    }
    if (fed_after_step) fed_after_step->push_back(inlet.fed_mass());
  }
  return s;
}

TEST(FeedInlet, FedMassFollowsTheFlowWithinHalfAParticle) {
  const Fixture f = MakeFixture();
  FeedInlet inlet(f.model, Config(f, 3));
  std::vector<double> fed;
  const double dt = 1e-3;
  Feed(inlet, 200, dt, &fed);
  ASSERT_EQ(inlet.deferred(), 0) << "an empty box always has room at 0.5 kg/s over 0.2 s";
  for (size_t k = 0; k < fed.size(); ++k) {
    EXPECT_NEAR(fed[k], 0.5 * (k + 1) * dt, 0.5 * f.largest_mass) << "after step " << k + 1;
  }
  // Shares by mass: each within one largest particle of its target.
  const auto& by = inlet.fed_mass_by_component();
  EXPECT_NEAR(by[0], 0.3 * inlet.fed_mass(), f.largest_mass);
  EXPECT_NEAR(by[1], 0.7 * inlet.fed_mass(), f.largest_mass);
}

TEST(FeedInlet, ClumpsLieInsideTheBoxAndApart) {
  const Fixture f = MakeFixture();
  const FeedInletConfig config = Config(f, 5);
  FeedInlet inlet(f.model, config);
  const DemState s = Feed(inlet, 100, 1e-3);
  ASSERT_GT(s.size(), 100u);
  const auto& shapes = f.model.config().shapes;
  for (size_t i = 0; i < s.size(); ++i) {
    const ClumpShape& a = shapes[s.shape[i]];
    for (size_t k = 0; k < a.offsets.size(); ++k) {
      const Eigen::Vector3d c = s.position[i] + s.orientation[i] * a.offsets[k];
      EXPECT_TRUE(config.box.Inflated(-a.radii[k] + 1e-12).Contains(c)) << "clump " << i << " sphere " << k;
    }
    for (size_t j = i + 1; j < s.size(); ++j) {
      const double gap = (s.position[i] - s.position[j]).norm() - BoundingRadius(a) - BoundingRadius(shapes[s.shape[j]]);
      EXPECT_GE(gap, 0.0) << "clumps " << i << " and " << j;
    }
  }
}

TEST(FeedInlet, SameSeedSameFeedOtherSeedOtherFeed) {
  const Fixture f = MakeFixture();
  FeedInlet a(f.model, Config(f, 11)), b(f.model, Config(f, 11)), c(f.model, Config(f, 12));
  const DemState sa = Feed(a, 50, 1e-3), sb = Feed(b, 50, 1e-3), sc = Feed(c, 50, 1e-3);
  ASSERT_EQ(sa.size(), sb.size());
  for (size_t i = 0; i < sa.size(); ++i) {
    EXPECT_EQ(sa.shape[i], sb.shape[i]);
    EXPECT_EQ(sa.position[i], sb.position[i]);
  }
  EXPECT_NE(sa.position.front(), sc.position.front());
}

TEST(FeedInlet, BoxTooSmallDefersInsteadOfOverlapping) {
  const Fixture f = MakeFixture();
  FeedInletConfig config = Config(f, 1);
  config.box = geometry::Aabb{Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(1e-3)};  // 1 mm: no clump fits
  FeedInlet inlet(f.model, config);
  const DemState s = Feed(inlet, 20, 1e-3);
  EXPECT_EQ(s.size(), 0u);
  EXPECT_EQ(inlet.inserted(), 0);
  EXPECT_GT(inlet.deferred(), 0);
}

}  // namespace
}  // namespace sorter::engine::dem
