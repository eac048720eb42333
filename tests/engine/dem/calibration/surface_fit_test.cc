// The surface fits against constructions whose angle is known exactly.
#include "engine/dem/calibration/surface_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace sorter::engine::dem {
namespace {

TEST(UpperProfile, KeepsTheHighestTopPerBinAndSkipsEmptyBins) {
  // Bins of 1 over [0, 4): bin 2 is empty, 5.0 is outside.
  const std::vector<double> x{0.2, 0.7, 1.5, 3.9, 5.0};
  const std::vector<double> top{1.0, 3.0, 2.0, 4.0, 9.0};
  const std::vector<ProfilePoint> p = UpperProfile(x, top, 0.0, 4.0, 1.0);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].coordinate, 0.5);
  EXPECT_EQ(p[0].height, 3.0);
  EXPECT_EQ(p[1].coordinate, 1.5);
  EXPECT_EQ(p[1].height, 2.0);
  EXPECT_EQ(p[2].coordinate, 3.5);
  EXPECT_EQ(p[2].height, 4.0);
}

TEST(FitLine, RecoversAnExactLineAndRefusesOnePoint) {
  std::vector<ProfilePoint> p;
  for (int k = 0; k < 5; ++k) p.push_back({100.0 + k, 3.0 - 0.5 * (100.0 + k)});
  const LineFit f = FitLine(p);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.slope, -0.5, 1e-12);  // centred sums: exact to rounding far from the origin
  EXPECT_NEAR(f.intercept, 3.0, 1e-9);
  EXPECT_FALSE(FitLine({{1.0, 2.0}}).ok);
  EXPECT_FALSE(FitLine({{1.0, 2.0}, {1.0, 3.0}}).ok);  // one coordinate: no slope
}

TEST(SlopeAngle, IsTheArctangentOfTheMagnitude) {
  EXPECT_NEAR(SlopeAngleDeg(1.0), 45.0, 1e-12);
  EXPECT_NEAR(SlopeAngleDeg(-std::sqrt(3.0)), 60.0, 1e-12);
}

// Spheres of radius r whose tops lie on a cone of half-angle 90 - theta around the axis
// (x, y) = (0.1, -0.2): the fit must return theta, whatever the spheres below the surface.
TEST(FitPile, ReadsTheConeAngle) {
  const double r = 1e-3, theta_deg = 30.0, slope = std::tan(theta_deg * std::numbers::pi / 180.0);
  const double height = 0.02, foot = height / slope;
  std::vector<Eigen::Vector3d> centres;
  std::vector<double> radii;
  for (double rho = 0.0; rho < foot + 5 * r; rho += 0.25 * r) {
    for (int k = 0; k < 8; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / 8 + rho;
      const double surface = std::max(0.0, height - slope * rho);
      const Eigen::Vector3d at(0.1 + rho * std::cos(phi), -0.2 + rho * std::sin(phi), 0.0);
      centres.push_back(at + Eigen::Vector3d(0.0, 0.0, surface - r));  // top on the cone
      radii.push_back(r);
      centres.push_back(at + Eigen::Vector3d(0.0, 0.0, 0.5 * surface));  // inside the pile
      radii.push_back(r);
    }
  }
  const PileFit fit = FitPile(centres, radii, Eigen::Vector2d(0.1, -0.2), 0.0, 2.0 * r, 3.0 * r, 0.25);
  // The foot is where the cone is 3 r high (within one bin of 2 r).
  EXPECT_NEAR(fit.foot_radius, (height - 3.0 * r) / slope, 2.0 * r);
  // Bin centres sit up to half a bin from the points that set their height: the line through
  // the bins is the cone shifted by < 1 r, its slope exact to the bin discretisation (1 deg).
  EXPECT_NEAR(fit.angle_deg, theta_deg, 1.0);
  EXPECT_GT(fit.line.points, 5);
}

TEST(FitDrumSurface, ReadsATiltedFlatBed) {
  // A bed surface through the axis tilted by 35 deg: z = tan(35 deg) x; spheres below it.
  const double r = 1e-3, slope = std::tan(35.0 * std::numbers::pi / 180.0);
  std::vector<Eigen::Vector3d> centres;
  std::vector<double> radii;
  for (double x = -0.05; x <= 0.05; x += 0.5 * r) {
    centres.emplace_back(x, 0.01, slope * x - r);
    radii.push_back(r);
    centres.emplace_back(x, 0.01, slope * x - 10 * r);
    radii.push_back(r);
  }
  const LineFit f = FitDrumSurface(centres, radii, 0.0, 0.02, 2.0 * r);
  ASSERT_TRUE(f.ok);
  // The upper envelope of a bin is its right (higher) end: an offset, not a slope error.
  EXPECT_NEAR(SlopeAngleDeg(f.slope), 35.0, 0.2);
}

}  // namespace
}  // namespace sorter::engine::dem
