#include "engine/fluid/grid_field.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace sorter::engine::fluid {
namespace {

EngineError CheckAxis(const std::vector<double>& v, const std::string& name) {
  if (v.size() < 2)
    return EngineError::Invalid(name + ": needs at least 2 nodes, has " + std::to_string(v.size()));
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]))
      return EngineError::Invalid(name + ": value " + std::to_string(i) + " is not finite");
    if (i > 0 && !(v[i] > v[i - 1])) {
      std::ostringstream m;
      m.precision(17);
      m << name << ": must be strictly increasing (" << name << "[" << i << "] = " << v[i] << " <= " << name << "["
        << i - 1 << "] = " << v[i - 1] << ")";
      return EngineError::Invalid(m.str());
    }
  }
  return EngineError::Ok();
}

// Index of the cell [v[i], v[i+1]] that holds t, and the fraction of the way through it.
// REQUIRES: v[0] <= t <= v.back().
void Locate(const std::vector<double>& v, double t, int* i, double* f) {
  const auto it = std::upper_bound(v.begin() + 1, v.end() - 1, t);
  const int cell = static_cast<int>(it - v.begin()) - 1;
  *i = cell;
  *f = (t - v[cell]) / (v[cell + 1] - v[cell]);
}

}  // namespace

EngineError ValidateGridFieldData(const GridFieldData& d, const char* prefix) {
  const std::string p(prefix);
  if (EngineError e = CheckAxis(d.x, p + ".x"); !e.ok()) return e;
  if (EngineError e = CheckAxis(d.y, p + ".y"); !e.ok()) return e;
  if (EngineError e = CheckAxis(d.z, p + ".z"); !e.ok()) return e;
  const size_t need = 3 * d.x.size() * d.y.size() * d.z.size();
  if (d.u.size() != need)
    return EngineError::Invalid(p + ".u: has " + std::to_string(d.u.size()) + " values, needs 3 nx ny nz = " +
                                std::to_string(need));
  for (size_t i = 0; i < d.u.size(); ++i) {
    if (!std::isfinite(d.u[i])) return EngineError::Invalid(p + ".u: value " + std::to_string(i) + " is not finite");
  }
  return EngineError::Ok();
}

EngineError GridField::Create(GridFieldData data, std::shared_ptr<const GridField>* out) {
  if (EngineError e = ValidateGridFieldData(data); !e.ok()) return e;
  out->reset(new GridField(std::move(data)));
  return EngineError::Ok();
}

GridField::GridField(GridFieldData data) : data_(std::move(data)) {
  bounds_.min = Eigen::Vector3d(data_.x.front(), data_.y.front(), data_.z.front());
  bounds_.max = Eigen::Vector3d(data_.x.back(), data_.y.back(), data_.z.back());
  for (size_t n = 0; n + 2 < data_.u.size(); n += 3)
    max_speed_ = std::max(max_speed_, Eigen::Vector3d(data_.u[n], data_.u[n + 1], data_.u[n + 2]).norm());
}

bool GridField::Velocity(const Eigen::Vector3d& p, Eigen::Vector3d* u) const {
  if (!bounds_.Contains(p)) return false;
  int i, j, k;
  double fx, fy, fz;
  Locate(data_.x, p.x(), &i, &fx);
  Locate(data_.y, p.y(), &j, &fy);
  Locate(data_.z, p.z(), &k, &fz);
  // Blend along z, then y, then x.
  auto along_z = [&](int ii, int jj) -> Eigen::Vector3d {  // a value: no expression over temporaries
    return (1.0 - fz) * NodeVelocity(ii, jj, k) + fz * NodeVelocity(ii, jj, k + 1);
  };
  const Eigen::Vector3d at_i = (1.0 - fy) * along_z(i, j) + fy * along_z(i, j + 1);
  const Eigen::Vector3d at_i1 = (1.0 - fy) * along_z(i + 1, j) + fy * along_z(i + 1, j + 1);
  *u = (1.0 - fx) * at_i + fx * at_i1;
  return true;
}

}  // namespace sorter::engine::fluid
