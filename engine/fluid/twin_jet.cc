#include "engine/fluid/twin_jet.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace sorter::engine {
namespace {
// Two outlets overlapping on the axis: sqrt(2) u0 at most (Reichardt superposition).
constexpr double kSqrt2Speed = 1.41421356237309504880;
}  // namespace

JetSource ResolveTwinJetSource(const TwinJetConfig& c) {
  JetSupply supply;
  supply.model = c.source;
  supply.supply_pressure = c.supply_pressure_gauge;
  supply.ambient_pressure = c.ambient_pressure;
  supply.supply_temperature = c.supply_temperature;
  supply.outlet_diameter = c.outlet_diameter;
  supply.exit_velocity = c.exit_velocity;
  return ResolveJetSource(supply);
}

TwinJet::TwinJet(const TwinJetConfig& c)
    : source_(ResolveTwinJetSource(c)),
      u0_(source_.exit_velocity),
      d_(source_.diameter),
      quarter_a2_(0.25 * c.outlet_spacing * c.outlet_spacing),
      b_(c.decay_constant),
      spread_(c.spread_rate),
      s0_(c.virtual_origin),
      length_(c.field_length),
      k_cut_(std::sqrt(std::log2(1.0 / c.cutoff_fraction))) {}

JetPose JetPose::FromAngle(double x, double z, double angle_deg) {
  const double a = angle_deg * std::numbers::pi / 180.0;
  JetPose pose;
  pose.outlet = {x, z};
  pose.axis = {std::cos(a), std::sin(a)};
  pose.normal = {-std::sin(a), std::cos(a)};
  return pose;
}

JetSlice2D::JetSlice2D(const TwinJet& jet, const JetPose& pose, std::shared_ptr<const fluid::SingleNozzleField> field)
    : jet_(jet), pose_(pose), field_(std::move(field)) {
  if (field_) {
    const geometry::Aabb box = field_->LocalBounds();
    field_lo_ = box.min;
    field_hi_ = box.max;
    slice_in_field_ = !box.empty() && box.min.y() <= 0.0 && box.max.y() >= 0.0;
  }
}

double JetSlice2D::AxisSpeed(double s) const {
  if (!field_) return jet_.SliceSpeed(s, 0.0);
  Eigen::Vector3d u;
  return slice_in_field_ && field_->Velocity(Eigen::Vector3d(s, 0.0, 0.0), &u) ? std::hypot(u.x(), u.z()) : 0.0;
}

double JetSlice2D::MaxSpeed() const { return field_ ? field_->MaxSpeed() : kSqrt2Speed * jet_.exit_velocity(); }

void JetSlice2D::Bounds(Eigen::Vector2d* lo, Eigen::Vector2d* hi) const {
  if (field_) {
    const Eigen::Vector2d corners[4] = {
        pose_.outlet + field_lo_.x() * pose_.axis + field_lo_.z() * pose_.normal,
        pose_.outlet + field_hi_.x() * pose_.axis + field_lo_.z() * pose_.normal,
        pose_.outlet + field_lo_.x() * pose_.axis + field_hi_.z() * pose_.normal,
        pose_.outlet + field_hi_.x() * pose_.axis + field_hi_.z() * pose_.normal};
    *lo = corners[0];
    *hi = corners[0];
    for (const auto& c : corners) {
      *lo = lo->cwiseMin(c);
      *hi = hi->cwiseMax(c);
    }
    return;
  }
  const double w0 = jet_.cutoff_factor() * jet_.HalfWidth(0.0);
  const double w1 = jet_.cutoff_factor() * jet_.HalfWidth(jet_.field_length());
  const Eigen::Vector2d far = pose_.outlet + jet_.field_length() * pose_.axis;
  const Eigen::Vector2d corners[4] = {pose_.outlet + w0 * pose_.normal, pose_.outlet - w0 * pose_.normal,
                                      far + w1 * pose_.normal, far - w1 * pose_.normal};
  *lo = corners[0];
  *hi = corners[0];
  for (const auto& c : corners) {
    *lo = lo->cwiseMin(c);
    *hi = hi->cwiseMax(c);
  }
}

}  // namespace sorter::engine
