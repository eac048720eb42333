// The free surface of a bed and the angle a lab reads off it.
//
// Both repose experiments measure an angle from the same construction (our choice; the
// seed reads its angles off photographs, Figs. ):
//  1. the upper profile: the coordinate across the surface (radius from the pile axis, or
//     horizontal distance from the drum axis) is cut into bins of one particle diameter;
//     each bin's height is the highest sphere top in it. Empty bins are left out.
//  2. a least-squares line through the bin centres and heights over a window that leaves
//     out what is not slope: the pile's foot and its rounded top, the drum's curved ends.
//  3. the angle is atan(|slope|) in degrees.
// Sphere tops rather than centres, so that a profile of clumps follows their outline.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace sorter::engine::dem {

struct ProfilePoint {
  double coordinate = 0.0;  // m, bin centre
  double height = 0.0;      // m, highest sphere top in the bin
};

// Bins [lo + k bin, lo + (k+1) bin) up to hi; points outside [lo, hi) are ignored.
// REQUIRES: bin > 0, hi > lo, coordinate and top of equal size.
std::vector<ProfilePoint> UpperProfile(const std::vector<double>& coordinate, const std::vector<double>& top, double lo,
                                       double hi, double bin);

struct LineFit {
  double slope = 0.0;      // height per coordinate
  double intercept = 0.0;  // m
  int points = 0;
  bool ok = false;         // at least two points with distinct coordinates
};

// Ordinary least squares height = intercept + slope * coordinate.
LineFit FitLine(const std::vector<ProfilePoint>& points);

// atan(|slope|) in degrees.
double SlopeAngleDeg(double slope);

// The pile of the static repose test: spheres (centres, radii) on a floor at floor_z, the
// pile axis vertical through axis_xy. Profile over the radius from the axis, bins of
// `bin`; the foot r_f is the outer edge of the outermost bin whose height above the floor
// is at least foot_height; the fit window is r in [inner_fraction r_f, r_f].
struct PileFit {
  double angle_deg = 0.0;
  double foot_radius = 0.0;  // m, r_f
  LineFit line;
  std::vector<ProfilePoint> profile;  // whole profile, heights above the floor
};
PileFit FitPile(const std::vector<Eigen::Vector3d>& centres, const std::vector<double>& radii,
                const Eigen::Vector2d& axis_xy, double floor_z, double bin, double foot_height,
                double inner_fraction);

// The bed in a drum whose axis is along y through (axis_x, axis_z): profile over
// x - axis_x within +- half_width, bins of `bin`.
LineFit FitDrumSurface(const std::vector<Eigen::Vector3d>& centres, const std::vector<double>& radii, double axis_x,
                       double half_width, double bin);

}  // namespace sorter::engine::dem
