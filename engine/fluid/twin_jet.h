// The analytic twin jet of one nozzle (PHYSICS.md §4, source 1) and its 2D slice.
//
// One nozzle has two round outlets of diameter d, side by side along y at centre distance a.
// Each outlet issues a self-similar round turbulent free jet:
//
//     u_c(s)  = min(u0, B u0 d / (s - s0))          centre-line speed, s along the axis
//     r_h(s)  = max(S (s - s0), d / 2)               half-width (speed is u_c / 2 there)
//     u(s, r) = u_c(s) exp(-ln2 r^2 / r_h^2)         Gaussian radial profile
//
// The two jets are superposed by Reichardt's momentum hypothesis, u^2 = u_1^2 + u_2^2, which
// makes the far field that of one jet with twice the momentum (speed x sqrt 2), as merged
// twin jets behave.
//
// The 2D slice used by the adjustment model is the x-z plane through the nozzle centre
// (y midway between the outlets), where each outlet is at lateral distance a/2:
//
//     u_slice(s, n) = sqrt(2) u_c(s) exp(-ln2 (n^2 + a^2/4) / r_h^2)
//
// with n the in-plane distance from the axis. The air moves along the axis.
//
// Exit speed and diameter: from the supply by one of the source models of jet_source.h
// (default: the momentum-equivalent source of a choked outlet, 367 m/s from 1.85 mm at the
// seed's 1.5 bar gauge through 1.6 mm outlets). The decay law and the near-field half-width
// use that diameter.
//
// Coupling region: the part of the field the particles feel. Along the axis 0 <= s <= L
// (the finite box the seed imported from CFD) and sideways |n| <= k r_h(s), where the
// profile has fallen to `cutoff_fraction` of the centre line: k = sqrt(log2(1/f)).
// Outside it no fluid work is done.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <memory>

#include "engine/fluid/jet_source.h"
#include "engine/fluid/single_nozzle_field.h"

namespace sorter::engine {

struct TwinJetConfig {
  JetSourceModel source = JetSourceModel::kChokedMomentum;  // jet_source.h
  // Pa above ambient; default 1.5 bar (seed §3.1.1). Read as an absolute pressure by
  // JetSourceModel::kIncompressibleAbsolute (the seed's "1.5 bar" read as absolute).
  double supply_pressure_gauge = 1.5e5;
  double ambient_pressure = 101325.0;     // Pa
  double supply_temperature = 293.15;     // K, total temperature of the supply air
  double exit_velocity = 0.0;             // m/s; 0 = derived from the pressures
  double outlet_diameter = 1.6e-3;        // m, d (seed: two outlets of 1.6 mm)
  double outlet_spacing = 2.5e-3;         // m, a: centre distance of the two outlets (our choice)
  double decay_constant = 6.0;            // B, round-jet centre-line decay constant
  double spread_rate = 0.095;             // S, d r_h / d s
  double virtual_origin = 0.0;            // m, s0
  double field_length = 0.10;             // m, L: length of the coupling region along the axis
  double cutoff_fraction = 0.01;          // f: sideways edge of the coupling region
};

// The source a configured jet starts from (jet_source.h).
JetSource ResolveTwinJetSource(const TwinJetConfig& config);

// Derived, immutable constants of a configured jet; cheap to copy.
class TwinJet {
 public:
  explicit TwinJet(const TwinJetConfig& config);

  double exit_velocity() const { return u0_; }
  // The source model's result: exit speed, starting diameter, momentum flux per outlet.
  const JetSource& source() const { return source_; }
  double field_length() const { return length_; }
  // u_c(s) of one outlet.
  double CentrelineSpeedSingle(double s) const {
    const double ds = s - s0_;
    return ds <= 0.0 ? u0_ : std::min(u0_, b_ * u0_ * d_ / ds);
  }
  // r_h(s).
  double HalfWidth(double s) const { return std::max(spread_ * (s - s0_), 0.5 * d_); }
  // Speed in the 2D slice at axial distance s and in-plane distance n from the axis.
  double SliceSpeed(double s, double n) const {
    const double rh = HalfWidth(s);
    return kSqrt2 * CentrelineSpeedSingle(s) * std::exp(-kLn2 * (n * n + quarter_a2_) / (rh * rh));
  }
  // Both of the above in one pass (the flight's right-hand side needs both): returns the
  // region margin and sets *speed when inside.
  double MarginAndSpeed(double s, double n, double* speed) const {
    const double ds = s - s0_;
    const double rh = std::max(spread_ * ds, 0.5 * d_);
    const double margin = std::min(std::min(s, length_ - s), k_cut_ * rh - std::abs(n));
    if (margin > 0.0) {
      const double uc = ds <= 0.0 ? u0_ : std::min(u0_, b_ * u0_ * d_ / ds);
      *speed = kSqrt2 * uc * std::exp(-kLn2 * (n * n + quarter_a2_) / (rh * rh));
    }
    return margin;
  }
  // Signed distance-like value: > 0 inside the coupling region, <= 0 outside.
  double RegionMargin(double s, double n) const {
    return std::min(std::min(s, length_ - s), k_cut_ * HalfWidth(s) - std::abs(n));
  }
  double cutoff_factor() const { return k_cut_; }

 private:
  static constexpr double kSqrt2 = 1.41421356237309504880;
  static constexpr double kLn2 = 0.69314718055994530942;
  JetSource source_;
  double u0_, d_, quarter_a2_, b_, spread_, s0_, length_, k_cut_;
};

// A jet placed in the x-z plane: outlet position and axis direction.
struct JetPose {
  Eigen::Vector2d outlet;
  Eigen::Vector2d axis;     // unit vector the air blows along
  Eigen::Vector2d normal;   // unit vector perpendicular to the axis (axis turned +90 deg)
  static JetPose FromAngle(double x, double z, double angle_deg);
};

// The air velocity field of one placed jet in the 2D slice: the x-z plane through the nozzle
// centre (y = 0 of the nozzle frame, single_nozzle_field.h) of the same single-nozzle field
// the 3D run tiles along the bar. Analytic by default (TwinJet's closed form, the fast path);
// with `field` set (an imported grid), that field's y = 0 slice: the in-plane components
// (along a and n) of its velocity, and its box as the coupling region, so the 2D model
// optimises the arrangement for the jet that fires in 3D. `jet` then only names the outlet
// geometry for the cost estimate and is not flown.
class JetSlice2D {
 public:
  JetSlice2D(const TwinJet& jet, const JetPose& pose, std::shared_ptr<const fluid::SingleNozzleField> field = nullptr);
  // Air velocity at p; zero outside the coupling region.
  Eigen::Vector2d Velocity(const Eigen::Vector2d& p) const {
    Eigen::Vector2d u = Eigen::Vector2d::Zero();
    MarginAndVelocity(p, &u);
    return u;
  }
  // The region margin at p (> 0 inside) and, when inside, the air velocity in *u.
  double MarginAndVelocity(const Eigen::Vector2d& p, Eigen::Vector2d* u) const {
    double s, n;
    Local(p, &s, &n);
    if (field_) {
      const double margin = FieldMargin(s, n);
      Eigen::Vector3d local;
      if (margin > 0.0 && field_->Velocity(Eigen::Vector3d(s, 0.0, n), &local))
        *u = local.x() * pose_.axis + local.z() * pose_.normal;
      return margin;
    }
    double speed = 0.0;
    const double margin = jet_.MarginAndSpeed(s, n, &speed);
    if (margin > 0.0) *u = speed * pose_.axis;
    return margin;
  }
  double RegionMargin(const Eigen::Vector2d& p) const {
    double s, n;
    Local(p, &s, &n);
    return field_ ? FieldMargin(s, n) : jet_.RegionMargin(s, n);
  }
  bool Inside(const Eigen::Vector2d& p) const { return RegionMargin(p) > 0.0; }
  // Axial and normal coordinates of p.
  void Local(const Eigen::Vector2d& p, double* s, double* n) const {
    const double dx = p.x() - pose_.outlet.x(), dz = p.y() - pose_.outlet.y();
    *s = dx * pose_.axis.x() + dz * pose_.axis.y();
    *n = dx * pose_.normal.x() + dz * pose_.normal.y();
  }
  // Axis-aligned box that contains the coupling region.
  void Bounds(Eigen::Vector2d* lo, Eigen::Vector2d* hi) const;
  // Speed on the axis at distance s from the outlet (m/s), whichever field is flown.
  double AxisSpeed(double s) const;
  // m/s, an upper bound of the air speed anywhere in the slice.
  double MaxSpeed() const;
  const JetPose& pose() const { return pose_; }
  const TwinJet& jet() const { return jet_; }
  bool gridded() const { return field_ != nullptr; }

 private:
  // Signed distance to the grid box's edges in the slice plane; <= 0 outside, and when the
  // box does not contain y = 0 the slice misses the field altogether.
  double FieldMargin(double s, double n) const {
    if (!slice_in_field_) return -1.0;
    return std::min(std::min(s - field_lo_.x(), field_hi_.x() - s), std::min(n - field_lo_.z(), field_hi_.z() - n));
  }
  TwinJet jet_;
  JetPose pose_;
  std::shared_ptr<const fluid::SingleNozzleField> field_;
  Eigen::Vector3d field_lo_ = Eigen::Vector3d::Zero(), field_hi_ = Eigen::Vector3d::Zero();
  bool slice_in_field_ = false;
};

}  // namespace sorter::engine
