#include "engine/dem/calibration/surface_fit.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

namespace sorter::engine::dem {

std::vector<ProfilePoint> UpperProfile(const std::vector<double>& coordinate, const std::vector<double>& top, double lo,
                                       double hi, double bin) {
  assert(bin > 0.0 && hi > lo && coordinate.size() == top.size());
  const size_t bins = static_cast<size_t>(std::ceil((hi - lo) / bin));
  std::vector<double> height(bins, -std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < coordinate.size(); ++i) {
    if (!(coordinate[i] >= lo && coordinate[i] < hi)) continue;
    const size_t k = std::min(bins - 1, static_cast<size_t>((coordinate[i] - lo) / bin));
    height[k] = std::max(height[k], top[i]);
  }
  std::vector<ProfilePoint> out;
  for (size_t k = 0; k < bins; ++k) {
    if (std::isfinite(height[k])) out.push_back({lo + (static_cast<double>(k) + 0.5) * bin, height[k]});
  }
  return out;
}

LineFit FitLine(const std::vector<ProfilePoint>& points) {
  LineFit f;
  f.points = static_cast<int>(points.size());
  if (points.size() < 2) return f;
  // Centred sums: the coordinates are a few cm from an origin that may be far away.
  double mx = 0.0, my = 0.0;
  for (const ProfilePoint& p : points) {
    mx += p.coordinate;
    my += p.height;
  }
  mx /= static_cast<double>(points.size());
  my /= static_cast<double>(points.size());
  double sxx = 0.0, sxy = 0.0;
  for (const ProfilePoint& p : points) {
    sxx += (p.coordinate - mx) * (p.coordinate - mx);
    sxy += (p.coordinate - mx) * (p.height - my);
  }
  if (!(sxx > 0.0)) return f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  f.ok = true;
  return f;
}

double SlopeAngleDeg(double slope) { return std::atan(std::abs(slope)) * 180.0 / std::numbers::pi; }

PileFit FitPile(const std::vector<Eigen::Vector3d>& centres, const std::vector<double>& radii,
                const Eigen::Vector2d& axis_xy, double floor_z, double bin, double foot_height,
                double inner_fraction) {
  PileFit fit;
  std::vector<double> r(centres.size()), top(centres.size());
  double r_max = bin;
  for (size_t i = 0; i < centres.size(); ++i) {
    r[i] = (centres[i].head<2>() - axis_xy).norm();
    top[i] = centres[i].z() + radii[i] - floor_z;
    r_max = std::max(r_max, r[i]);
  }
  fit.profile = UpperProfile(r, top, 0.0, r_max + bin, bin);
  for (const ProfilePoint& p : fit.profile) {
    if (p.height >= foot_height) fit.foot_radius = std::max(fit.foot_radius, p.coordinate + 0.5 * bin);
  }
  std::vector<ProfilePoint> window;
  for (const ProfilePoint& p : fit.profile) {
    if (p.coordinate >= inner_fraction * fit.foot_radius && p.coordinate <= fit.foot_radius) window.push_back(p);
  }
  fit.line = FitLine(window);
  // A pile falls outward: a rising "flank" is no pile, so it reads as 0 deg.
  fit.angle_deg = fit.line.ok && fit.line.slope < 0.0 ? SlopeAngleDeg(fit.line.slope) : 0.0;
  return fit;
}

LineFit FitDrumSurface(const std::vector<Eigen::Vector3d>& centres, const std::vector<double>& radii, double axis_x,
                       double half_width, double bin) {
  std::vector<double> x(centres.size()), top(centres.size());
  for (size_t i = 0; i < centres.size(); ++i) {
    x[i] = centres[i].x() - axis_x;
    top[i] = centres[i].z() + radii[i];
  }
  return FitLine(UpperProfile(x, top, -half_width, half_width, bin));
}

}  // namespace sorter::engine::dem
