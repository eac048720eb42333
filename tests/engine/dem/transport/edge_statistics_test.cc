// Edge crossings and their summary: a clump moving downstream is counted once, at its
// first crossing, with its velocity; one that starts past the edge is never counted; the
// summary statistics match hand-computed values.
#include "engine/dem/transport/edge_statistics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sorter::engine::dem {
namespace {

TEST(Summarise, MatchesHandComputedValues) {
  const SampleSummary s = Summarise({5.0, 1.0, 4.0, 2.0, 3.0});
  EXPECT_EQ(s.count, 5);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(2.5));  // sample standard deviation
  EXPECT_DOUBLE_EQ(s.p05, 1.2);             // numpy's linear interpolation: 1 + 0.05 * 4
  EXPECT_DOUBLE_EQ(s.p95, 4.8);
  const SampleSummary empty = Summarise({});
  EXPECT_EQ(empty.count, 0);
  EXPECT_TRUE(std::isnan(empty.mean));
}

TEST(EdgeCounter, CountsEachClumpOnceAtItsFirstCrossing) {
  DemModelConfig c;
  c.materials = {"B"};
  c.pairs = SeedMaterialPairTable();
  c.shapes = {SingleSphere(2e-3, 2500.0, 0)};
  c.gravity = Eigen::Vector3d::Zero();
  DemModel model;
  ASSERT_TRUE(DemModel::Build(c, &model).ok());
  DemWorld world(model);
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  ASSERT_TRUE(world.AddClump(0, Eigen::Vector3d(-0.001, 0, 0), Eigen::Vector3d(1.0, 0, 0), q, Eigen::Vector3d::Zero()).ok());
  ASSERT_TRUE(world.AddClump(0, Eigen::Vector3d(0.001, 0.1, 0), Eigen::Vector3d(1.0, 0, 0), q, Eigen::Vector3d::Zero()).ok());
  ASSERT_TRUE(world.AddClump(0, Eigen::Vector3d(-0.001, 0.2, 0), Eigen::Vector3d(-1.0, 0, 0), q, Eigen::Vector3d::Zero()).ok());
  EdgeCounter edge(0.0, {0}, {model.config().shapes[0].mass});
  std::vector<EdgeCrossing> crossings;
  edge.Observe(world, &crossings);
  for (int k = 0; k < 500; ++k) {  // 5 ms: the first clump crosses after 1 ms
    ASSERT_TRUE(world.Step().ok());
    edge.Observe(world, &crossings);
  }
  ASSERT_EQ(crossings.size(), 1u);
  EXPECT_EQ(crossings[0].clump, world.state().id[0]);
  EXPECT_DOUBLE_EQ(crossings[0].velocity.x(), 1.0);
  EXPECT_NEAR(crossings[0].time, 1e-3, 1.5e-5);  // the step at which x passes 0
  EXPECT_TRUE(edge.Crossed(crossings[0].clump));
}

}  // namespace
}  // namespace sorter::engine::dem
