#include "engine/adjust/sorter_geometry_2d.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace sorter::engine {
namespace {

double Deg(double d) { return d * std::numbers::pi / 180.0; }

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

double PointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

bool SegmentsIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d) {
  const double d1 = Cross(b - a, c - a), d2 = Cross(b - a, d - a);
  const double d3 = Cross(d - c, a - c), d4 = Cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

bool InsideConvexQuad(const Eigen::Vector2d& p, const Quad& q) {
  int sign = 0;
  for (int i = 0; i < 4; ++i) {
    const double c = Cross(q[(i + 1) % 4] - q[i], p - q[i]);
    const int s = c > 0 ? 1 : (c < 0 ? -1 : 0);
    if (s == 0) continue;
    if (sign == 0) sign = s;
    if (s != sign) return false;
  }
  return true;
}

}  // namespace

OpeningLine RejectOpening(const RejectContainerPlacement& c) {
  const double a = Deg(c.opening_angle_deg);
  OpeningLine line;
  line.p0 = {c.x, c.z};
  line.along = {-std::cos(a), std::sin(a)};
  line.inward = {std::sin(a), std::cos(a)};
  line.length = c.opening_length;
  return line;
}

Quad RejectContainerQuad(const RejectContainerPlacement& c) {
  const OpeningLine o = RejectOpening(c);
  const Eigen::Vector2d p1 = o.p0 + o.length * o.along;
  return {o.p0, p1, p1 + c.depth * o.inward, o.p0 + c.depth * o.inward};
}

Quad AcceptContainerQuad(const AcceptContainerPlacement& c, double centre_x) {
  const double h = 0.5 * c.opening_width;
  return {Eigen::Vector2d(centre_x - h, c.z), Eigen::Vector2d(centre_x + h, c.z),
          Eigen::Vector2d(centre_x + h, c.z - c.depth), Eigen::Vector2d(centre_x - h, c.z - c.depth)};
}

double SignedDistanceToQuad(const Eigen::Vector2d& p, const Quad& q) {
  double d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i) d = std::min(d, PointSegmentDistance(p, q[i], q[(i + 1) % 4]));
  return InsideConvexQuad(p, q) ? -d : d;
}

double QuadGap(const Quad& a, const Quad& b) {
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      if (SegmentsIntersect(a[i], a[(i + 1) % 4], b[j], b[(j + 1) % 4])) return 0.0;
    }
  }
  if (InsideConvexQuad(a[0], b) || InsideConvexQuad(b[0], a)) return 0.0;
  double gap = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i) {
    gap = std::min(gap, SignedDistanceToQuad(a[i], b));
    gap = std::min(gap, SignedDistanceToQuad(b[i], a));
  }
  return std::max(gap, 0.0);
}

}  // namespace sorter::engine
