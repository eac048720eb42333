#include "engine/dem/clump/shape_data.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "engine/dem/clump/sampling.h"

namespace sorter::engine {

ShapeDataConfig DefaultShapeDataConfig() { return ShapeDataConfig{}; }

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void MeanAndError(const std::vector<double>& v, double* mean, double* error) {
  const double n = static_cast<double>(v.size());
  double m = 0.0;
  for (double x : v) m += x;
  m /= n;
  *mean = m;
  if (v.size() < 2) {
    *error = kNaN;
    return;
  }
  double ss = 0.0;
  for (double x : v) ss += (x - m) * (x - m);
  *error = std::sqrt(ss / (n - 1.0) / n);
}

// An orthonormal pair spanning the plane normal to unit n (IEEE basic operations only).
void PlaneBasis(const Eigen::Vector3d& n, Eigen::Vector3d* u, Eigen::Vector3d* v) {
  const Eigen::Vector3d a = n.cwiseAbs();
  Eigen::Vector3d helper = Eigen::Vector3d::UnitX();
  if (a.y() <= a.x() && a.y() <= a.z()) helper = Eigen::Vector3d::UnitY();
  if (a.z() < a.x() && a.z() < a.y()) helper = Eigen::Vector3d::UnitZ();
  *u = n.cross(helper).normalized();
  *v = n.cross(*u);
}

// Area of the union of discs (centres cx, cy; radii r) by counting pixel centres of the
// lattice (shift + k) h.
double RasterArea(const std::vector<double>& cx, const std::vector<double>& cy,
                  const std::vector<double>& r, int pixels, double sx, double sy) {
  double xlo = 1e300, xhi = -1e300, ylo = 1e300, yhi = -1e300;
  for (std::size_t i = 0; i < r.size(); ++i) {
    xlo = std::min(xlo, cx[i] - r[i]);
    xhi = std::max(xhi, cx[i] + r[i]);
    ylo = std::min(ylo, cy[i] - r[i]);
    yhi = std::max(yhi, cy[i] + r[i]);
  }
  const double h = std::max(xhi - xlo, yhi - ylo) / pixels;
  std::int64_t j0, j1;
  clump_internal::LatticeRange(ylo + sy * h, h, ylo, yhi, &j0, &j1);
  std::vector<std::pair<double, double>> chords;
  chords.reserve(r.size());
  double count = 0.0;
  for (std::int64_t j = j0; j <= j1; ++j) {
    const double y = ylo + (static_cast<double>(j) + sy) * h;
    chords.clear();
    for (std::size_t i = 0; i < r.size(); ++i) {
      const double dy = y - cy[i];
      const double q = r[i] * r[i] - dy * dy;
      if (q > 0.0) {
        const double half = std::sqrt(q);
        chords.emplace_back(cx[i] - half, cx[i] + half);
      }
    }
    clump_internal::MergeIntervals(&chords);
    for (const auto& [a, b] : chords) {
      std::int64_t k0, k1;
      clump_internal::LatticeRange(xlo + sx * h, h, a, b, &k0, &k1);
      if (k1 >= k0) count += static_cast<double>(k1 - k0 + 1);
    }
  }
  return count * h * h;
}

double RasterAreaAlong(const ClumpTemplate& clump, const Eigen::Vector3d& direction, int pixels,
                       double sx, double sy) {
  Eigen::Vector3d u, v;
  PlaneBasis(direction.normalized(), &u, &v);
  const int n = clump.sphere_count();
  std::vector<double> cx(n), cy(n);
  for (int i = 0; i < n; ++i) {
    cx[i] = clump.offsets[i].dot(u);
    cy[i] = clump.offsets[i].dot(v);
  }
  return RasterArea(cx, cy, clump.radii, pixels, sx, sy);
}

// Caliper width along unit n.
double Width(const ClumpTemplate& clump, const Eigen::Vector3d& n) {
  double hi = -1e300, lo = 1e300;
  for (int i = 0; i < clump.sphere_count(); ++i) {
    const double s = clump.offsets[i].dot(n);
    hi = std::max(hi, s + clump.radii[i]);
    lo = std::min(lo, s - clump.radii[i]);
  }
  return hi - lo;
}

}  // namespace

ProjectionAreas ComputeProjectionAreas(const ClumpTemplate& clump, const DirectionTable& table,
                                       int pixels, int replicas, std::uint64_t seed) {
  assert(pixels >= 2 && replicas >= 1);
  clump_internal::SplitMix64 rng(seed);
  ProjectionAreas out;
  out.area.resize(table.size());
  out.area_error.resize(table.size());
  std::vector<double> values(replicas);
  for (int d = 0; d < table.size(); ++d) {
    for (int k = 0; k < replicas; ++k) {
      double sx = 0.5, sy = 0.5;
      if (replicas > 1) {
        sx = rng.Uniform();
        sy = rng.Uniform();
      }
      values[k] = RasterAreaAlong(clump, table.direction(d), pixels, sx, sy);
    }
    MeanAndError(values, &out.area[d], &out.area_error[d]);
  }
  return out;
}

double ProjectionArea(const ClumpTemplate& clump, const Eigen::Vector3d& direction, int pixels) {
  return RasterAreaAlong(clump, direction, pixels, 0.5, 0.5);
}

void ComputeSurfaceArea(const ClumpTemplate& clump, int points_per_sphere, int replicas,
                        std::uint64_t seed, double* area, double* error) {
  assert(points_per_sphere >= 1 && replicas >= 1);
  const int n = clump.sphere_count();
  const int m = points_per_sphere;
  // Fibonacci lattice on the unit sphere: equal-area bands in z, golden-angle longitudes.
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  std::vector<Eigen::Vector3d> unit(m);
  for (int i = 0; i < m; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / m;
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double a = golden_angle * i;
    unit[i] = Eigen::Vector3d(rho * std::cos(a), rho * std::sin(a), z);
  }
  clump_internal::SplitMix64 rng(seed);
  std::vector<double> values(replicas);
  for (int k = 0; k < replicas; ++k) {
    Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
    if (replicas > 1) {
      // Shoemake's uniform random unit quaternion.
      const double u1 = rng.Uniform(), u2 = rng.Uniform(), u3 = rng.Uniform();
      const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
      const double t2 = 2.0 * std::numbers::pi * u2, t3 = 2.0 * std::numbers::pi * u3;
      rot = Eigen::Quaterniond(b * std::cos(t3), a * std::sin(t2), a * std::cos(t2),
                               b * std::sin(t3))
                .normalized()
                .toRotationMatrix();
    }
    double total = 0.0;
    for (int s = 0; s < n; ++s) {
      const double r = clump.radii[s];
      int kept = 0;
      for (int i = 0; i < m; ++i) {
        const Eigen::Vector3d q = clump.offsets[s] + r * (rot * unit[i]);
        bool buried = false;
        for (int t = 0; t < n && !buried; ++t) {
          if (t != s) buried = (q - clump.offsets[t]).squaredNorm() < clump.radii[t] * clump.radii[t];
        }
        kept += buried ? 0 : 1;
      }
      total += 4.0 * std::numbers::pi * r * r * kept / m;
    }
    values[k] = total;
  }
  MeanAndError(values, area, error);
}

double SmallestDimension(const ClumpTemplate& clump) {
  assert(clump.sphere_count() > 0);
  static const DirectionTable scan = DirectionTable::Icosphere(3);
  // Width(n) = Width(-n): scanning all directions is redundant but keeps this simple.
  std::vector<std::pair<double, int>> ranked;
  ranked.reserve(scan.size());
  for (int i = 0; i < scan.size(); ++i) ranked.emplace_back(Width(clump, scan.direction(i)), i);
  std::sort(ranked.begin(), ranked.end());
  double best = ranked[0].first;
  // Refine from the best few (the width function has kinks, so more than one start).
  for (int start = 0; start < 4; ++start) {
    Eigen::Vector3d n = scan.direction(ranked[start].second);
    double w = ranked[start].first;
    double step = 0.1;  // rad, about half the scan spacing
    while (step > 1e-9) {
      Eigen::Vector3d u, v;
      PlaneBasis(n, &u, &v);
      bool improved = false;
      const double du[8] = {1, -1, 0, 0, 0.7071067811865476, -0.7071067811865476,
                            0.7071067811865476, -0.7071067811865476};
      const double dv[8] = {0, 0, 1, -1, 0.7071067811865476, 0.7071067811865476,
                            -0.7071067811865476, -0.7071067811865476};
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d trial = (n + step * (du[k] * u + dv[k] * v)).normalized();
        const double wt = Width(clump, trial);
        if (wt < w) {
          w = wt;
          n = trial;
          improved = true;
          break;
        }
      }
      if (!improved) step *= 0.5;
    }
    best = std::min(best, w);
  }
  return best;
}

ShapeData ShapeData::Compute(const ClumpTemplate& clump, double volume, double volume_error,
                             const ShapeDataConfig& config) {
  assert(ValidateClumpTemplate(clump).empty() && volume > 0.0);
  ShapeData s;
  s.volume_ = volume;
  s.d_eq_ = std::cbrt(6.0 * volume / std::numbers::pi);
  s.equivalent_cross_section_ = 0.25 * std::numbers::pi * s.d_eq_ * s.d_eq_;
  ComputeSurfaceArea(clump, config.surface_points_per_sphere, config.surface_replicas,
                     config.seed, &s.surface_, &s.surface_error_);
  s.phi_ = std::numbers::pi * s.d_eq_ * s.d_eq_ / s.surface_;
  // phi ~ V^(2/3) / S: relative errors add in quadrature (independent samplers).
  const double rel_v = (2.0 / 3.0) * volume_error / volume;
  const double rel_s = s.surface_error_ / s.surface_;
  s.phi_error_ = s.phi_ * std::sqrt(rel_v * rel_v + rel_s * rel_s);
  s.smallest_ = SmallestDimension(clump);
  s.table_ = DirectionTable::Icosphere(config.direction_subdivisions);
  s.projection_ = ComputeProjectionAreas(clump, s.table_, config.projection_pixels,
                                         config.projection_replicas, config.seed ^ 0xA5A5u);
  s.area_min_ = *std::min_element(s.projection_.area.begin(), s.projection_.area.end());
  s.area_max_ = *std::max_element(s.projection_.area.begin(), s.projection_.area.end());
  for (int i = 0; i < s.table_.size(); ++i) {
    s.max_rel_area_error_ =
        std::max(s.max_rel_area_error_, s.projection_.area_error[i] / s.projection_.area[i]);
  }
  return s;
}

}  // namespace sorter::engine
