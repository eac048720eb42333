// The analytic twin jet of one nozzle in 3D (PHYSICS.md §4, source 1): the field whose
// y = 0 slice is engine/fluid/twin_jet.h's 2D model, so that the 2D adjustment model and
// the 3D sorting run see the same jet.
//
// Two round outlets of diameter d sit on the across-the-bar axis at y = -a/2 and +a/2
// (a: TwinJetConfig::outlet_spacing). Each issues a self-similar round free jet along +a:
//
//     u_c(s)    = min(u0, B u0 d / (s - s0))        centre-line speed
//     r_h(s)    = max(S (s - s0), d / 2)             half-width
//     u_i(s, r) = u_c(s) exp(-ln2 r_i^2 / r_h^2)     r_i: distance from outlet i's axis
//
// superposed by Reichardt's hypothesis u^2 = u_1^2 + u_2^2, exactly as twin_jet.h does in
// its slice (there r_1 = r_2 = sqrt(n^2 + a^2/4), so u = sqrt 2 u_1): this field evaluated
// at y = 0 is TwinJet::SliceSpeed to rounding.
//
// Simplification (as in the 2D model): the air moves along the axis, u = (u, 0, 0) in the
// nozzle frame. The entrainment's radial inflow is neglected; it is a few percent of the
// axial speed inside the jet and matters only at its edge, where the speed is small anyway.
//
// Coupling region: 0 <= s <= L (TwinJetConfig::field_length) and a distance from the nearer
// outlet's axis of at most k r_h(s), with k = TwinJet::cutoff_factor() (the profile of that
// outlet has fallen to cutoff_fraction there). Both bounds are closed.
#pragma once

#include <memory>

#include "engine/core/engine_error.h"
#include "engine/fluid/single_nozzle_field.h"
#include "engine/fluid/twin_jet.h"

namespace sorter::engine::fluid {

// InvalidConfig naming the field ("<prefix>.outlet_diameter: must be > 0") when a value is
// outside the range the formulas need.
EngineError ValidateTwinJetConfig(const TwinJetConfig& config, const char* prefix = "jet");

class AnalyticTwinJetField final : public SingleNozzleField {
 public:
  // Validates, then builds.
  static EngineError Create(const TwinJetConfig& config, std::shared_ptr<const AnalyticTwinJetField>* out);
  // REQUIRES: ValidateTwinJetConfig(config).ok().
  explicit AnalyticTwinJetField(const TwinJetConfig& config);

  bool Velocity(const Eigen::Vector3d& p_local, Eigen::Vector3d* u_local) const override;
  Aabb LocalBounds() const override;
  // sqrt(2) u0: two overlapping outlets each at most the exit velocity.
  double MaxSpeed() const override;

  // Reichardt speed at (s, y, n) without the region test, m/s.
  double Speed(double s, double y, double n) const;
  const TwinJet& jet() const { return jet_; }
  double outlet_spacing() const { return spacing_; }

 private:
  TwinJet jet_;
  double spacing_;
};

}  // namespace sorter::engine::fluid
