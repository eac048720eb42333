#include "engine/dem/clump/mass_properties.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "engine/dem/clump/sampling.h"

namespace sorter::engine {

MassPropertiesConfig DefaultMassPropertiesConfig() { return MassPropertiesConfig{}; }

namespace {

// Raw moments of one lattice estimate about a reference point: sum of 1, r, r r^T times
// the point weight h^3.
struct RawMoments {
  double m0 = 0.0;
  Eigen::Vector3d m1 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d m2 = Eigen::Matrix3d::Zero();
};

RawMoments SampleOnce(const ClumpTemplate& clump, const Eigen::Vector3d& ref,
                      const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double h,
                      const Eigen::Vector3d& shift) {
  // Lattice points ref + (k + shift) h, coordinates relative to ref (the box centre) to
  // keep the second moments free of cancellation.
  const Eigen::Vector3d l = lo - ref, u = hi - ref;
  std::int64_t jy0, jy1, jz0, jz1;
  clump_internal::LatticeRange(shift.y() * h, h, l.y(), u.y(), &jy0, &jy1);
  clump_internal::LatticeRange(shift.z() * h, h, l.z(), u.z(), &jz0, &jz1);
  const double x0 = shift.x() * h;
  const int n = clump.sphere_count();
  std::vector<Eigen::Vector3d> c(n);
  for (int i = 0; i < n; ++i) c[i] = clump.offsets[i] - ref;
  std::vector<std::pair<double, double>> chords;
  chords.reserve(n);
  // Sums of x^0, x^1, x^2 over the points of the current line, then weighted by y, z.
  double s0 = 0, sx = 0, sy = 0, sz = 0, sxx = 0, syy = 0, szz = 0, sxy = 0, sxz = 0, syz = 0;
  for (std::int64_t kz = jz0; kz <= jz1; ++kz) {
    const double z = (static_cast<double>(kz) + shift.z()) * h;
    for (std::int64_t ky = jy0; ky <= jy1; ++ky) {
      const double y = (static_cast<double>(ky) + shift.y()) * h;
      chords.clear();
      for (int i = 0; i < n; ++i) {
        const double dy = y - c[i].y(), dz = z - c[i].z();
        const double q = clump.radii[i] * clump.radii[i] - dy * dy - dz * dz;
        if (q > 0.0) {
          const double half = std::sqrt(q);
          chords.emplace_back(c[i].x() - half, c[i].x() + half);
        }
      }
      if (chords.empty()) continue;
      clump_internal::MergeIntervals(&chords);
      double c0 = 0, c1 = 0, c2 = 0;  // count, sum x, sum x^2 on this line
      for (const auto& [a, b] : chords) {
        std::int64_t k0, k1;
        clump_internal::LatticeRange(x0, h, a, b, &k0, &k1);
        for (std::int64_t k = k0; k <= k1; ++k) {
          const double x = x0 + static_cast<double>(k) * h;
          c0 += 1.0;
          c1 += x;
          c2 += x * x;
        }
      }
      s0 += c0;
      sx += c1;
      sxx += c2;
      sy += y * c0;
      sz += z * c0;
      syy += y * y * c0;
      szz += z * z * c0;
      sxy += y * c1;
      sxz += z * c1;
      syz += y * z * c0;
    }
  }
  const double w = h * h * h;
  RawMoments m;
  m.m0 = s0 * w;
  m.m1 = Eigen::Vector3d(sx, sy, sz) * w;
  m.m2 << sxx, sxy, sxz, sxy, syy, syz, sxz, syz, szz;
  m.m2 *= w;
  return m;
}

// Principal decomposition with ascending moments and a right-handed axis set.
void Principal(const Eigen::Matrix3d& inertia, Eigen::Vector3d* moments, Eigen::Matrix3d* axes) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(inertia);
  *moments = solver.eigenvalues();  // ascending by Eigen's contract
  *axes = solver.eigenvectors();
  if (axes->determinant() < 0.0) axes->col(2) = -axes->col(2);
}

double StandardError(const std::vector<double>& v) {
  const std::size_t n = v.size();
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(n);
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / static_cast<double>(n - 1) / static_cast<double>(n));
}

}  // namespace

MassProperties ComputeMassProperties(const ClumpTemplate& clump, double density,
                                     const MassPropertiesConfig& config) {
  assert(ValidateClumpTemplate(clump).empty());
  assert(density > 0.0 && config.cells_per_axis >= 2 && config.replicas >= 1);
  Eigen::Vector3d lo, hi;
  ClumpBounds(clump, &lo, &hi);
  const Eigen::Vector3d ref = 0.5 * (lo + hi);
  const double h = (hi - lo).maxCoeff() / config.cells_per_axis;

  clump_internal::SplitMix64 rng(config.seed);
  const int r = config.replicas;
  std::vector<double> vol(r), cen[3], in[9], pm[3];
  for (auto& v : cen) v.resize(r);
  for (auto& v : in) v.resize(r);
  for (auto& v : pm) v.resize(r);
  RawMoments sum;
  for (int k = 0; k < r; ++k) {
    Eigen::Vector3d shift(0.5, 0.5, 0.5);
    if (r > 1) shift = Eigen::Vector3d(rng.Uniform(), rng.Uniform(), rng.Uniform());
    const RawMoments m = SampleOnce(clump, ref, lo, hi, h, shift);
    sum.m0 += m.m0;
    sum.m1 += m.m1;
    sum.m2 += m.m2;
    // Per-replica derived values, for the error estimate only.
    vol[k] = m.m0;
    const Eigen::Vector3d c = m.m1 / m.m0;
    const Eigen::Matrix3d cov = m.m2 - m.m0 * c * c.transpose();
    const Eigen::Matrix3d inertia =
        density * (cov.trace() * Eigen::Matrix3d::Identity() - cov);
    Eigen::Vector3d moments;
    Eigen::Matrix3d axes;
    Principal(inertia, &moments, &axes);
    for (int i = 0; i < 3; ++i) {
      cen[i][k] = c[i] + ref[i];
      pm[i][k] = moments[i];
    }
    for (int i = 0; i < 9; ++i) in[i][k] = inertia(i / 3, i % 3);
  }
  // Values from the pooled lattice points of all replicas (the replica mean of the raw
  // moments, which is what the errors describe).
  const double inv = 1.0 / r;
  const double v = sum.m0 * inv;
  const Eigen::Vector3d c = sum.m1 / sum.m0;
  const Eigen::Matrix3d cov = sum.m2 * inv - v * c * c.transpose();
  MassProperties p;
  p.volume = v;
  p.volume_error = StandardError(vol);
  p.mass = density * v;
  p.mass_error = density * p.volume_error;
  p.centre = c + ref;
  p.inertia = density * (cov.trace() * Eigen::Matrix3d::Identity() - cov);
  Principal(p.inertia, &p.principal_moments, &p.principal_axes);
  for (int i = 0; i < 3; ++i) {
    p.centre_error[i] = StandardError(cen[i]);
    p.principal_moments_error[i] = StandardError(pm[i]);
  }
  for (int i = 0; i < 9; ++i) p.inertia_error(i / 3, i % 3) = StandardError(in[i]);
  return p;
}

ClumpTemplate ToPrincipalFrame(const ClumpTemplate& clump, const MassProperties& props) {
  ClumpTemplate out = clump;
  for (auto& o : out.offsets) o = props.principal_axes.transpose() * (o - props.centre);
  return out;
}

}  // namespace sorter::engine
