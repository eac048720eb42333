#include "engine/adjust/adjustment_table.h"

#include <gtest/gtest.h>

namespace sorter::engine {
namespace {

std::vector<AdjustmentRow> Rows() {
  AdjustmentRow a, b, other;
  a.material = b.material = "brick";
  other.material = "sand";
  a.particle_velocity = 1.0;
  a.d_x_c = 0.01;
  a.activation_x = 0.05;
  a.activation_duration = 4e-3;
  b.particle_velocity = 2.0;
  b.d_x_c = 0.03;
  b.activation_x = 0.09;
  b.activation_duration = 2e-3;
  other.particle_velocity = 1.5;
  other.d_x_c = 9.0;
  return {b, other, a};  // unordered on purpose
}

TEST(InterpolateAdjustment, PiecewiseLinearInParticleVelocity) {
  bool clamped = true;
  const AdjustmentRow r = InterpolateAdjustment(Rows(), "brick", 1.25, &clamped);
  EXPECT_FALSE(clamped);
  EXPECT_NEAR(r.d_x_c, 0.015, 1e-15);
  EXPECT_NEAR(r.activation_x, 0.06, 1e-15);
  EXPECT_NEAR(r.activation_duration, 3.5e-3, 1e-15);
  EXPECT_EQ(r.material, "brick");
}

TEST(InterpolateAdjustment, ClampsOutsideTheTable) {
  bool clamped = false;
  const AdjustmentRow r = InterpolateAdjustment(Rows(), "brick", 3.0, &clamped);
  EXPECT_TRUE(clamped);
  EXPECT_EQ(r.d_x_c, 0.03);
  const AdjustmentRow exact = InterpolateAdjustment(Rows(), "brick", 1.0, &clamped);
  EXPECT_FALSE(clamped);
  EXPECT_EQ(exact.d_x_c, 0.01);
}

}  // namespace
}  // namespace sorter::engine
