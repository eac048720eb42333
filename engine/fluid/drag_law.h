// Drag of the air on a particle (PHYSICS.md §4), at the particle's centroid, no torque:
//
//   F   = 1/2 rho_f |u_rel| c_D A eps^(1 - chi) u_rel,     u_rel = u_f - u_p
//   c_D = 8/(Re sqrt(phi_perp)) + 16/(Re sqrt(phi)) + 3/(sqrt(Re) phi^(3/4))
//         + 0.42 10^(0.4 (-log10 phi)^0.2) / phi_perp                  (Hoelzer & Sommerfeld 2008)
//   chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2)                      (Di Felice 1994)
//   Re  = eps rho_f d_eq |u_rel| / eta_f
//
// Written as a relaxation rate, m du_p/dt = m k u_rel with
//
//   k = 1/2 rho_f |u_rel| c_D A eps^(1 - chi) / m      (1/s; 1/k is the particle's response time)
//
// which drag_relaxation.h integrates exactly over a step.
//
// Reference area A: Hoelzer & Sommerfeld define c_D on the cross-section of the
// volume-equivalent sphere, pi d_eq^2 / 4; the seed multiplies it by the projection area
// A_perp normal to u_rel. The seed's choice is the default (DragAreaReference::kProjection).
//
// Small |u_rel|: k is evaluated as |u_rel| c_D multiplied out, (8/sqrt(phi_perp) +
// 16/sqrt(phi)) eta/(eps rho d_eq) + 3 sqrt(|u_rel| eta/(eps rho d_eq)) / phi^(3/4) +
// C_inf |u_rel|, which is the same quantity without the 0 x infinity at u_rel = 0: there
// k is the Stokes-regime limit, finite, and c_D is reported as +infinity.
//
// Sphericity phi slightly above 1 (sampling noise on a near-sphere) counts as 1 in the
// Newton term's exponent, where (-log10 phi)^0.2 is undefined for phi > 1.
#pragma once

#include <Eigen/Core>

#include "engine/core/engine_error.h"

namespace sorter::engine::fluid {

struct AirProperties {
  double density = 1.2;      // kg/m^3, rho_f; default 1.2 (PHYSICS.md §4)
  double viscosity = 1.8e-5; // Pa s, eta_f; default 1.8e-5 (PHYSICS.md §4)
};
// InvalidConfig naming the field ("air.density: must be > 0 kg/m^3").
EngineError ValidateAirProperties(const AirProperties& air);

enum class DragAreaReference {
  kProjection,        // A_perp(u_rel direction), as the seed does (default)
  kEquivalentSphere,  // pi d_eq^2 / 4, as Hoelzer & Sommerfeld define c_D
};

// What drag needs of a particle apart from its orientation; the caller adds A_perp and
// phi_perp for the current direction of u_rel in the clump's frame
// (ShapeData::ProjectionArea(d), ShapeData::CrosswiseSphericity(d)).
struct DragShape {
  double mass = 0.0;  // kg; REQUIRES > 0
  double d_eq = 0.0;  // m, volume-equivalent diameter; REQUIRES > 0
  double phi = 1.0;   // sphericity; REQUIRES > 0
};

// c_D of Hoelzer & Sommerfeld. REQUIRES: re > 0, phi > 0, phi_perp > 0.
double HolzerSommerfeldCd(double re, double phi, double phi_perp);

// chi of Di Felice. Any re >= 0 (re = 0 gives 3.7).
double DiFeliceExponent(double re);

struct DragRate {
  double k_per_s = 0.0;   // 1/s, relaxation rate k
  double reynolds = 0.0;  // Re
  double cd = 0.0;        // c_D; +infinity at Re = 0
  double chi = 0.0;       // Di Felice exponent
  double area = 0.0;      // m^2, the reference area used
};

// k and its ingredients for a particle of `shape` with projection area a_perp (m^2) and
// crosswise sphericity phi_perp in the direction of u_rel = u_f - u_p (m/s).
// REQUIRES: a_perp > 0, phi_perp > 0, porosity in (0, 1], air valid.
DragRate ComputeDragRate(const DragShape& shape, double a_perp, double phi_perp, const Eigen::Vector3d& u_rel,
                         const AirProperties& air, double porosity = 1.0,
                         DragAreaReference area_reference = DragAreaReference::kProjection);

}  // namespace sorter::engine::fluid
