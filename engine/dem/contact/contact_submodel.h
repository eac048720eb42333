// The three sub-model interfaces of a contact law (STYLE.md 6, after LAMMPS GRANULAR's
// gran_sub_mod): normal, tangential, rolling. ContactLaw (contact_law.h) computes the
// geometry once and calls them in this fixed order, each seeing the results before it
// (Coulomb needs |F_n|, rolling needs |F_n| and k_t).
//
// Each sub-model is stateless and shared by all contacts of a law; per-pair constants live
// in PairCoefficients (derived once per material pair, not per step), per-contact history
// in ContactState.
#pragma once

#include <Eigen/Core>
#include <string_view>

#include "engine/core/engine_error.h"
#include "engine/dem/contact/contact_geometry.h"
#include "engine/dem/contact/contact_params.h"

namespace sorter::engine {

// Per-pair constants. Spring and dashpot scale linearly with the effective mass of the
// contact (both k_n and gamma_n are m* times a rate), so storing them per unit mass makes
// the expensive part (the corrected damping solve) a once-per-pair cost.
struct PairCoefficients {
  ContactPairParams params;
  double k_n_per_mass = 0.0;      // 1/s^2: k_n = m* k_n_per_mass
  double gamma_n_per_mass = 0.0;  // 1/s:   gamma_n = m* gamma_n_per_mass
  // Hertz-Mindlin's damping constant eta [-] (normal_hertz.h); 0 for the linear law.
  double hertz_damping = 0.0;
};

struct NormalResult {
  double force = 0.0;    // N, magnitude of the normal force on i along +n (>= 0)
  double k_n = 0.0;      // N/m, this contact's normal stiffness
  double gamma_n = 0.0;  // N s/m, this contact's normal damping
};

struct TangentialResult {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // N, on i at the contact point
  double k_t = 0.0;                                 // N/m
  bool sliding = false;                             // at the Coulomb cap this step
};

class NormalModel {
 public:
  virtual ~NormalModel() = default;
  virtual std::string_view name() const = 0;
  // Fills the per-pair part of *out from out->params; error if the params are invalid.
  virtual EngineError Prepare(PairCoefficients* out) const = 0;
  virtual NormalResult Compute(const ContactGeometry& g, const PairCoefficients& c) const = 0;
};

class TangentialModel {
 public:
  virtual ~TangentialModel() = default;
  virtual std::string_view name() const = 0;
  virtual TangentialResult Compute(const ContactGeometry& g, const PairCoefficients& c,
                                   const NormalResult& normal, ContactState* state) const = 0;
};

class RollingModel {
 public:
  virtual ~RollingModel() = default;
  virtual std::string_view name() const = 0;
  // Returns the rolling-resistance torque on i (j gets its negative).
  virtual Eigen::Vector3d Compute(const ContactGeometry& g, const PairCoefficients& c,
                                  const NormalResult& normal, const TangentialResult& tangential,
                                  ContactState* state) const = 0;
};

}  // namespace sorter::engine
