// Physics validation of the full adjustment study (seed §5.2 trends) on the seed's two
// materials with the default settings, i.e. exactly what a user gets.
#include "engine/adjust/adjustment_study.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "engine/adjust/seed_materials.h"
#include "tests/common/rank_correlation.h"

namespace sorter::engine {
namespace {

const AdjustmentStudyResult& SeedStudy() {
  static const AdjustmentStudyResult result = [] {
    AdjustmentStudyConfig c;
    c.materials = SeedMaterials();
    c.work_precision.enabled = false;
    AdjustmentStudyResult r;
    const EngineError e = RunAdjustmentStudy(c, NullObserver(), &r);
    EXPECT_TRUE(e.ok()) << e.message;
    return r;
  }();
  return result;
}

// Spearman rank correlation: the GA is stochastic (the seed saw oscillations too), so
// trends are judged by rank, never by strict monotonicity.
using sorter::testing::Spearman;

std::vector<double> Column(const std::string& material, double AdjustmentRow::*field) {
  std::vector<double> out;
  for (const auto& r : SeedStudy().rows) {
    if (r.material == material) out.push_back(r.*field);
  }
  return out;
}

class SeedTrend : public ::testing::TestWithParam<std::string> {};

TEST_P(SeedTrend, ContainerAndNozzleMoveDownstreamAndTurnMoreAsParticlesGetFaster) {
  const std::vector<double> v = Column(GetParam(), &AdjustmentRow::particle_velocity);
  ASSERT_EQ(v.size(), 11u);
  // Seed §5.2: displacements of reject container and nozzle grow nearly linearly.
  EXPECT_GT(Spearman(v, Column(GetParam(), &AdjustmentRow::d_x_c)), 0.8);
  EXPECT_GT(Spearman(v, Column(GetParam(), &AdjustmentRow::d_x_n)), 0.8);
  // Rotations grow in magnitude: the opening steepens (alpha up), the jet turns
  // clockwise toward the flatter paths (beta down).
  EXPECT_GT(Spearman(v, Column(GetParam(), &AdjustmentRow::d_alpha_deg)), 0.6);
  // The jet angle is the least constrained of the four (its effect trades against the
  // outlet's x), and with the envelope's extremes it scatters most between velocities:
  // judged against the one-sided 10 % critical value of Spearman's rho for n = 11 (0.41).
  EXPECT_LT(Spearman(v, Column(GetParam(), &AdjustmentRow::d_beta_deg)), -0.41);
}

TEST_P(SeedTrend, ActivationOffsetFallsAndTheDeflectionAngleShrinks) {
  const std::vector<double> v = Column(GetParam(), &AdjustmentRow::particle_velocity);
  // Seed §5.2: tau decreases (nearly linearly) with particle velocity.
  EXPECT_LT(Spearman(v, Column(GetParam(), &AdjustmentRow::activation_offset)), -0.9);
  // The seed's cause for the shorter activation: a smaller deflection angle.
  EXPECT_LT(Spearman(v, Column(GetParam(), &AdjustmentRow::deflection_angle_deg)), -0.9);
}

TEST_P(SeedTrend, ActivationDurationStaysShortAtEveryVelocity) {
  // Seed: Delta t "declines overall" from 4.4 ms at 1.1 m/s. In this model it does not:
  // the clearance constraint holds the vertical gap between the undeflected paths and the
  // reject window nearly constant, so the impulse (and, with u_jet >> v_p, the duration)
  // needed to bridge it is about the same at every speed (README, "The adjustment model";
  // docs/adjustment-sensitivity.md shows Δt against clearance, margin and jet source). What
  // must hold is that it stays in a narrow band below the seed's 4.4 ms.
  const std::vector<double> dt = Column(GetParam(), &AdjustmentRow::activation_duration);
  const double lo = *std::min_element(dt.begin(), dt.end()), hi = *std::max_element(dt.begin(), dt.end());
  EXPECT_GT(lo, 2e-4);
  EXPECT_LT(hi, 4.4e-3);
  EXPECT_LT(hi / lo, 3.0);
}

TEST_P(SeedTrend, AllTwelveRepresentativesEnterTheOpeningAtEveryVelocity) {
  for (const auto& r : SeedStudy().rows) {
    if (r.material != GetParam()) continue;
    EXPECT_EQ(r.particle_count, 12);
    EXPECT_EQ(r.hits_geometry, 12) << r.material << " at " << r.belt_velocity << " m/s, jet permanently open";
    EXPECT_EQ(r.hits_timing, 12) << r.material << " at " << r.belt_velocity << " m/s, pulsed";
    EXPECT_NEAR(r.activation_x, r.particle_velocity * r.activation_offset + r.edge_x, 1e-15);
    EXPECT_GE(r.generations_geometry, 30);
    EXPECT_GE(r.generations_timing, 30);
  }
}

INSTANTIATE_TEST_SUITE_P(SeedMaterials, SeedTrend, ::testing::Values("brick", "sand_lime_brick"));

AdjustmentStudyConfig SmallStudy(int threads) {
  AdjustmentStudyConfig c;
  c.materials = SeedMaterials();
  c.belt_velocities = {1.1, 1.9};
  c.ga.population = 40;
  c.ga.min_generations = 5;
  c.ga.max_generations = 8;
  c.work_precision.time_steps = {1e-3, 5e-4};
  c.work_precision.tolerances = {1e-4};
  c.work_precision.timing_repeats = 1;
  c.threads = threads;
  return c;
}

TEST(AdjustmentStudy, IdenticalForTheSameSeedAndAnyThreadCount) {
  AdjustmentStudyResult one, two, again;
  ASSERT_TRUE(RunAdjustmentStudy(SmallStudy(1), NullObserver(), &one).ok());
  ASSERT_TRUE(RunAdjustmentStudy(SmallStudy(2), NullObserver(), &two).ok());
  ASSERT_TRUE(RunAdjustmentStudy(SmallStudy(2), NullObserver(), &again).ok());
  ASSERT_EQ(one.rows.size(), 4u);
  for (size_t i = 0; i < one.rows.size(); ++i) {
    for (const auto* other : {&two, &again}) {
      const AdjustmentRow &a = one.rows[i], &b = other->rows[i];
      EXPECT_EQ(a.d_alpha_deg, b.d_alpha_deg);
      EXPECT_EQ(a.d_beta_deg, b.d_beta_deg);
      EXPECT_EQ(a.d_x_c, b.d_x_c);
      EXPECT_EQ(a.d_x_n, b.d_x_n);
      EXPECT_EQ(a.activation_duration, b.activation_duration);
      EXPECT_EQ(a.activation_offset, b.activation_offset);
      EXPECT_EQ(a.objective_timing, b.objective_timing);
    }
  }
  AdjustmentStudyConfig other_seed = SmallStudy(2);
  other_seed.seed = 99;
  AdjustmentStudyResult different;
  ASSERT_TRUE(RunAdjustmentStudy(other_seed, NullObserver(), &different).ok());
  EXPECT_NE(different.rows[0].d_x_c, one.rows[0].d_x_c);
}

class StopAfter : public RunObserver {
 public:
  explicit StopAfter(int calls) : left_(calls) {}
  void OnProgress(const RunProgress& p) override {
    --left_;
    last_ = p.fraction;
  }
  bool ShouldStop() override { return left_ <= 0; }
  double last_ = -1.0;

 private:
  int left_;
};

TEST(AdjustmentStudy, ReportsProgressAndStopsWhenAsked) {
  StopAfter observer(5);
  AdjustmentStudyResult r;
  const EngineError e = RunAdjustmentStudy(SmallStudy(2), observer, &r);
  EXPECT_EQ(e.kind, EngineErrorKind::kCancelled);
  EXPECT_GT(observer.last_, 0.0);
  EXPECT_LT(observer.last_, 1.0);
}

TEST(AdjustmentStudy, RefusesAnEmptyMaterialList) {
  AdjustmentStudyConfig c = SmallStudy(1);
  c.materials.clear();
  AdjustmentStudyResult r;
  const EngineError e = RunAdjustmentStudy(c, NullObserver(), &r);
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_NE(e.message.find("materials"), std::string::npos);
}

}  // namespace
}  // namespace sorter::engine
