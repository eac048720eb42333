// The occupancy raster against exact areas: one disc covers pi r^2 of the window (to the
// raster's resolution), overlapping discs count once, particles in flight do not count,
// and materials are told apart.
#include "engine/dem/transport/occupancy_raster.h"

#include <gtest/gtest.h>

#include <numbers>

namespace sorter::engine::dem {
namespace {

constexpr double kPi = std::numbers::pi;

OccupancyWindow Window(double cell) {
  OccupancyWindow w;
  w.x_min = -0.02;
  w.x_max = 0.0;
  w.y_min = 0.0;
  w.y_max = 0.02;
  w.z_max = 0.01;
  w.cell = cell;
  return w;
}

// Tolerance: a disc of radius r on cells of size h gets its area right to about the
// cells its rim cuts, 2 pi r h, in the worst case; cell-centre sampling errs far less, so
// 0.5 % at r/h = 60 is a comfortable bound that still catches a wrong footprint (a square
// instead of a disc would be 27 % off, a diameter for a radius 300 %).
TEST(OccupancyRaster, OneDiscCoversPiRSquared) {
  OccupancyRaster raster(Window(0.05e-3), 1);
  const double r = 3e-3;
  raster.AddSphere(Eigen::Vector3d(-0.01, 0.01, 0.002), r, 0);
  const double exact = kPi * r * r / (0.02 * 0.02);
  EXPECT_NEAR(raster.Fraction(), exact, 0.005 * exact);
  EXPECT_NEAR(raster.Fraction(0), exact, 0.005 * exact);
}

TEST(OccupancyRaster, OverlapCountsOnceAndTheWindowClips) {
  OccupancyRaster raster(Window(0.05e-3), 1);
  const double r = 3e-3;
  raster.AddSphere(Eigen::Vector3d(-0.01, 0.01, 0.002), r, 0);
  const double one = raster.Fraction();
  raster.AddSphere(Eigen::Vector3d(-0.01, 0.01, 0.004), r, 0);  // same footprint, stacked
  EXPECT_DOUBLE_EQ(raster.Fraction(), one);
  raster.Clear();
  raster.AddSphere(Eigen::Vector3d(0.0, 0.01, 0.002), r, 0);  // centred on the edge: half inside
  EXPECT_NEAR(raster.Fraction(), 0.5 * one, 0.01 * one);
}

TEST(OccupancyRaster, ParticlesInFlightDoNotCount) {
  OccupancyRaster raster(Window(0.1e-3), 1);
  raster.AddSphere(Eigen::Vector3d(-0.01, 0.01, 0.02), 3e-3, 0);  // above z_max
  EXPECT_EQ(raster.Fraction(), 0.0);
}

TEST(OccupancyRaster, MaterialsAreToldApart) {
  OccupancyRaster raster(Window(0.05e-3), 2);
  const double r = 2e-3;
  raster.AddSphere(Eigen::Vector3d(-0.015, 0.005, 0.002), r, 0);
  raster.AddSphere(Eigen::Vector3d(-0.005, 0.015, 0.002), r, 1);
  EXPECT_NEAR(raster.Fraction(0), raster.Fraction(1), 1e-3);
  EXPECT_NEAR(raster.Fraction(), raster.Fraction(0) + raster.Fraction(1), 1e-12);
}

}  // namespace
}  // namespace sorter::engine::dem
