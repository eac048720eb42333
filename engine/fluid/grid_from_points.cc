#include "engine/fluid/grid_from_points.h"

#include <algorithm>
#include <cassert>
#include <sstream>
#include <string>

namespace sorter::engine::fluid {
namespace {

constexpr const char* kAxisName[3] = {"a", "y", "n"};

// The grid lines of one axis: the first (smallest) member of each line, and its mean.
struct AxisLines {
  std::vector<double> first;
  std::vector<double> mean;
  int Index(double v) const {
    return static_cast<int>(std::upper_bound(first.begin(), first.end(), v) - first.begin()) - 1;
  }
};

AxisLines Cluster(std::vector<double> values, double tolerance) {
  std::sort(values.begin(), values.end());
  AxisLines lines;
  double sum = 0.0;
  long long members = 0;
  for (double v : values) {
    if (lines.first.empty() || v - lines.first.back() > tolerance) {
      if (members > 0) lines.mean.push_back(sum / static_cast<double>(members));
      lines.first.push_back(v);
      sum = 0.0;
      members = 0;
    }
    sum += v;
    ++members;
  }
  if (members > 0) lines.mean.push_back(sum / static_cast<double>(members));
  return lines;
}

}  // namespace

EngineError GridFromPoints(const std::vector<FieldSample>& samples, double tolerance, double slab_width,
                           GridFromPointsResult* out) {
  assert(tolerance > 0.0 && slab_width > 0.0);
  if (samples.empty()) return EngineError::Invalid("field points: none");
  AxisLines axes[3];
  for (int a = 0; a < 3; ++a) {
    std::vector<double> values;
    values.reserve(samples.size());
    for (const FieldSample& s : samples) values.push_back(s.p[a]);
    axes[a] = Cluster(std::move(values), tolerance);
  }
  const size_t n[3] = {axes[0].mean.size(), axes[1].mean.size(), axes[2].mean.size()};
  const int flat_axes = (n[0] == 1) + (n[1] == 1) + (n[2] == 1);
  if (flat_axes >= 2)
    return EngineError::Invalid("field points: all " + std::to_string(samples.size()) +
                                " lie on a line (or at one point); need a plane or a volume");
  if (flat_axes == 1 && n[1] != 1) {
    const char* flat = n[0] == 1 ? kAxisName[0] : kAxisName[2];
    return EngineError::Invalid(std::string("field points: lie in a plane normal to the nozzle's ") + flat +
                                " axis; only a plane normal to the across-the-bar axis y can be extruded "
                                "across the slab (check the jet and across axes of the import)");
  }
  // Overflow-safe: the product only matters when it equals the sample count.
  const size_t count = samples.size();
  const bool fills = n[0] <= count && n[1] <= count && n[2] <= count && n[0] * n[1] <= count &&
                     n[0] * n[1] * n[2] == count;
  if (!fills) {
    std::ostringstream m;
    m << "field points: the " << count << " points do not lie on a rectilinear grid: they have " << n[0] << " x "
      << n[1] << " x " << n[2] << " distinct coordinates along (a, y, n) within " << tolerance
      << " m, which needs one point per node; interpolate an unstructured export onto a regular grid first "
         "(e.g. a structured sampling set or ParaView's Resample To Image)";
    return EngineError::Invalid(m.str());
  }
  // node -> index of the sample that filled it, or -1
  std::vector<long long> owner(count, -1);
  for (size_t s = 0; s < count; ++s) {
    const FieldSample& p = samples[s];
    const size_t i = axes[0].Index(p.p.x()), j = axes[1].Index(p.p.y()), k = axes[2].Index(p.p.z());
    long long& o = owner[(i * n[1] + j) * n[2] + k];
    if (o >= 0) {
      std::ostringstream m;
      m << "field points: lines " << samples[o].line << " and " << p.line << " fall on the same grid node (" << i
        << ", " << j << ", " << k << ") within " << tolerance << " m";
      return EngineError::Invalid(m.str());
    }
    o = static_cast<long long>(s);
  }

  GridFromPointsResult r;
  r.data.x = axes[0].mean;
  r.data.z = axes[2].mean;
  const bool extrude = n[1] == 1;
  r.extruded = extrude;
  r.plane_y = axes[1].mean.front();
  r.data.y = extrude ? std::vector<double>{-0.5 * slab_width, 0.5 * slab_width} : axes[1].mean;
  const size_t ny = r.data.y.size();
  r.data.u.assign(3 * n[0] * ny * n[2], 0.0);
  for (size_t i = 0; i < n[0]; ++i) {
    for (size_t j = 0; j < ny; ++j) {
      for (size_t k = 0; k < n[2]; ++k) {
        const size_t source_j = extrude ? 0 : j;
        const Eigen::Vector3d& u = samples[owner[(i * n[1] + source_j) * n[2] + k]].u;
        double* dst = &r.data.u[3 * ((i * ny + j) * n[2] + k)];
        dst[0] = u.x();
        dst[1] = u.y();
        dst[2] = u.z();
      }
    }
  }
  *out = std::move(r);
  return EngineError::Ok();
}

}  // namespace sorter::engine::fluid
