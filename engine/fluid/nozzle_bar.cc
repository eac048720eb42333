#include "engine/fluid/nozzle_bar.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

namespace sorter::engine::fluid {

EngineError ValidateNozzleBarConfig(const NozzleBarConfig& c) {
  if (c.nozzle_count < 1) return EngineError::Invalid("nozzle_bar.nozzle_count: must be >= 1");
  if (!(std::isfinite(c.pitch) && c.pitch > 0.0)) return EngineError::Invalid("nozzle_bar.pitch: must be > 0 m");
  if (!std::isfinite(c.y_centre)) return EngineError::Invalid("nozzle_bar.y_centre: must be finite");
  if (!std::isfinite(c.outlet_x)) return EngineError::Invalid("nozzle_bar.outlet_x: must be finite");
  if (!std::isfinite(c.outlet_z)) return EngineError::Invalid("nozzle_bar.outlet_z: must be finite");
  if (!(c.jet_angle_deg >= -90.0 && c.jet_angle_deg <= 90.0))
    return EngineError::Invalid("nozzle_bar.jet_angle_deg: must be in [-90, 90]");
  return EngineError::Ok();
}

NozzleBar::NozzleBar(const NozzleBarConfig& config, std::shared_ptr<const SingleNozzleField> field)
    : config_(config), field_(std::move(field)) {
  assert(ValidateNozzleBarConfig(config).ok());
  assert(field_ != nullptr);
  y_first_ = config_.y_centre - 0.5 * config_.nozzle_count * config_.pitch;
  const double beta = config_.jet_angle_deg * std::numbers::pi / 180.0;
  const double c = std::cos(beta), s = std::sin(beta);
  world_to_local_ << c, 0.0, s,  //
      0.0, 1.0, 0.0,             //
      -s, 0.0, c;

  // The local box's corners in the world, for the first and the last nozzle; y is the
  // same axis in both frames, so the slabs clip it directly.
  const Aabb local = field_->LocalBounds();
  const Eigen::Matrix3d local_to_world = world_to_local_.transpose();
  for (int k : {0, config_.nozzle_count - 1}) {
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d q((corner & 1) ? local.max.x() : local.min.x(),
                              (corner & 2) ? local.max.y() : local.min.y(),
                              (corner & 4) ? local.max.z() : local.min.z());
      bounds_.Extend(NozzleCentre(k) + local_to_world * q);
    }
  }
  bounds_.min.y() = std::max(bounds_.min.y(), y_first_);
  bounds_.max.y() = std::min(bounds_.max.y(), y_first_ + config_.nozzle_count * config_.pitch);
}

Eigen::Vector3d NozzleBar::NozzleCentre(int k) const {
  return {config_.outlet_x, y_first_ + (k + 0.5) * config_.pitch, config_.outlet_z};
}

int NozzleBar::NozzleAt(double y) const {
  const double t = (y - y_first_) / config_.pitch;
  if (!(t >= 0.0 && t < config_.nozzle_count)) return -1;
  return static_cast<int>(std::floor(t));
}

bool NozzleBar::AirVelocity(const Eigen::Vector3d& p, const double* opening_fraction, Eigen::Vector3d* u) const {
  const int k = NozzleAt(p.y());
  if (k < 0) return false;
  const double open = opening_fraction[k];
  assert(open >= 0.0 && open <= 1.0);
  if (!(open > 0.0)) return false;
  Eigen::Vector3d u_local;
  if (!field_->Velocity(world_to_local_ * (p - NozzleCentre(k)), &u_local)) return false;
  *u = open * (world_to_local_.transpose() * u_local);
  return true;
}

}  // namespace sorter::engine::fluid
