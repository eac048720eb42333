#include "engine/fluid/drag_law.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

namespace sorter::engine::fluid {
namespace {

// The Newton-regime term of c_D times phi_perp: 0.42 10^(0.4 (-log10 phi)^0.2).
double NewtonTermTimesPhiPerp(double phi) {
  const double minus_log = std::max(0.0, -std::log10(phi));
  return 0.42 * std::pow(10.0, 0.4 * std::pow(minus_log, 0.2));
}

}  // namespace

EngineError ValidateAirProperties(const AirProperties& air) {
  if (!(std::isfinite(air.density) && air.density > 0.0)) return EngineError::Invalid("air.density: must be > 0 kg/m^3");
  if (!(std::isfinite(air.viscosity) && air.viscosity > 0.0))
    return EngineError::Invalid("air.viscosity: must be > 0 Pa s");
  return EngineError::Ok();
}

double HolzerSommerfeldCd(double re, double phi, double phi_perp) {
  assert(re > 0.0 && phi > 0.0 && phi_perp > 0.0);
  return 8.0 / (re * std::sqrt(phi_perp)) + 16.0 / (re * std::sqrt(phi)) + 3.0 / (std::sqrt(re) * std::pow(phi, 0.75)) +
         NewtonTermTimesPhiPerp(phi) / phi_perp;
}

double DiFeliceExponent(double re) {
  const double t = 1.5 - std::log10(re);
  return 3.7 - 0.65 * std::exp(-0.5 * t * t);
}

DragRate ComputeDragRate(const DragShape& shape, double a_perp, double phi_perp, const Eigen::Vector3d& u_rel,
                         const AirProperties& air, double porosity, DragAreaReference area_reference) {
  assert(shape.mass > 0.0 && shape.d_eq > 0.0 && shape.phi > 0.0);
  assert(a_perp > 0.0 && phi_perp > 0.0);
  assert(porosity > 0.0 && porosity <= 1.0);
  const double speed = u_rel.norm();
  // nu_eff = eta / (eps rho d): Re = speed / nu_eff.
  const double nu_eff = air.viscosity / (porosity * air.density * shape.d_eq);
  DragRate r;
  r.reynolds = speed / nu_eff;
  r.chi = DiFeliceExponent(r.reynolds);
  // |u_rel| c_D multiplied out (see the header): finite at u_rel = 0.
  const double speed_cd = (8.0 / std::sqrt(phi_perp) + 16.0 / std::sqrt(shape.phi)) * nu_eff +
                          3.0 * std::sqrt(speed * nu_eff) / std::pow(shape.phi, 0.75) +
                          NewtonTermTimesPhiPerp(shape.phi) / phi_perp * speed;
  r.cd = speed > 0.0 ? speed_cd / speed : std::numeric_limits<double>::infinity();
  r.area = area_reference == DragAreaReference::kProjection ? a_perp
                                                            : 0.25 * std::numbers::pi * shape.d_eq * shape.d_eq;
  const double voidage = porosity == 1.0 ? 1.0 : std::pow(porosity, 1.0 - r.chi);
  r.k_per_s = 0.5 * air.density * speed_cd * r.area * voidage / shape.mass;
  return r;
}

}  // namespace sorter::engine::fluid
