// Parameters of one material pair as a contact law consumes them (PHYSICS.md §3).
//
// These are per pair, not per contact: the per-contact constants (k_n, gamma_n, k_t, ...)
// depend on the pair's effective mass and radius and are derived in the sub-models from
// the ContactGeometry. Values of a material pair come from the MaterialPairTable
// (material_pairs.h); the rest are engine defaults documented here.
#pragma once

namespace sorter::engine {

struct ContactPairParams {
  // e, coefficient of restitution of a head-on collision [-]. REQUIRES: 0 < e <= 1.
  // Default 0.5 (no physical meaning; a scene always sets it from the pair table).
  double restitution = 0.5;
  // t_c, duration of a head-on collision [s]. Default 5e-4 s (seed §3.3). REQUIRES: > 0.
  double contact_time = 5e-4;
  // mu, Coulomb sliding friction [-]. Default 0.5. REQUIRES: >= 0.
  double sliding_friction = 0.5;
  // mu_r, rolling friction [-] (dimensionless: torque = mu_r |F_n| R_r). Default 0.
  double rolling_friction = 0.0;
  // nu, Poisson ratio used for k_t / k_n = 2(1-nu)/(2-nu) [-]. Default 0.25 (our choice,
  // PHYSICS.md §3). REQUIRES: 0 <= nu < 1.
  double poisson_ratio = 0.25;
  // Tangential damping as a fraction of critical damping 2 sqrt(m* k_t) [-]. Default 0
  // (off): the seed's Eq. (4) has a pure spring.
  double tangential_damping_ratio = 0.0;
  // Rolling viscous damping ratio of the elastic-plastic model (Ai et al. 2011, eta_r) [-].
  // Default 0.3 (the paper's recommended value). Unused by the other rolling models.
  double rolling_damping_ratio = 0.3;
  // E* and G* of the pair [Pa], from both materials' Young's modulus and Poisson ratio
  // (normal_hertz.h). Used by hertz_mindlin and mindlin_no_slip only; 0 = not given.
  double effective_young_modulus = 0.0;
  double effective_shear_modulus = 0.0;
};

inline ContactPairParams DefaultContactPairParams() { return ContactPairParams{}; }

}  // namespace sorter::engine
