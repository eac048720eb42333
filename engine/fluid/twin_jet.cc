#include "engine/fluid/twin_jet.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sorter::engine {
namespace {
constexpr double kGamma = 1.4;          // air, ratio of specific heats
constexpr double kGasConstant = 287.05; // J/(kg K), dry air
}  // namespace

double OutletExitVelocity(double gauge, double ambient, double t0) {
  const double p0 = ambient + gauge;
  const double pressure_ratio = ambient / p0;
  const double critical = std::pow(2.0 / (kGamma + 1.0), kGamma / (kGamma - 1.0));  // 0.528
  if (pressure_ratio <= critical) {
    const double t_throat = t0 * 2.0 / (kGamma + 1.0);
    return std::sqrt(kGamma * kGasConstant * t_throat);
  }
  // Subsonic: isentropic expansion to ambient pressure at the exit.
  const double t_exit = t0 * std::pow(pressure_ratio, (kGamma - 1.0) / kGamma);
  return std::sqrt(2.0 * kGamma / (kGamma - 1.0) * kGasConstant * (t0 - t_exit));
}

TwinJet::TwinJet(const TwinJetConfig& c)
    : u0_(c.exit_velocity > 0.0
              ? c.exit_velocity
              : OutletExitVelocity(c.supply_pressure_gauge, c.ambient_pressure, c.supply_temperature)),
      d_(c.outlet_diameter),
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

Eigen::Vector2d JetSlice2D::Velocity(const Eigen::Vector2d& p) const {
  double s, n;
  Local(p, &s, &n);
  if (jet_.RegionMargin(s, n) <= 0.0) return Eigen::Vector2d::Zero();
  return jet_.SliceSpeed(s, n) * pose_.axis;
}

void JetSlice2D::Bounds(Eigen::Vector2d* lo, Eigen::Vector2d* hi) const {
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
