// The source of a round free jet from one nozzle outlet (PHYSICS.md §4): which exit speed and
// diameter the self-similar jet of twin_jet.h starts from.
//
// A self-similar round jet far from its outlet is fixed by its momentum flux J alone
// (u_c ~ sqrt(J / rho_a) / s), so the readings differ in J:
//   - sonic_at_ambient_density: the choked exit speed u* at the geometric diameter d, as if
//     the air at the exit had ambient density: J = rho_a u*^2 A. It undercounts a choked
//     outlet (the exit air is denser than ambient and above ambient pressure): 0.24 N at the
//     seed's 1.5 bar gauge through 1.6 mm. Kept to compare with earlier results.
//   - choked_momentum (default): the momentum-equivalent source of the real outlet. Choked
//     (p_a / p0 < 0.528): exit at the throat state (p*, T*, rho* = p* / (R T*), u*) and
//     J = mdot u* + (p* - p_a) A, the exit momentum plus the pressure thrust (0.44 N at 1.5 bar
//     gauge). Subsonic: isentropic exit at ambient pressure, J = rho_e u_e^2 A. The jet then
//     starts at the fully expanded speed u_e = sqrt(2 gamma/(gamma - 1) R T0 (1 - (p_a/p0)^((gamma-1)/gamma)))
//     (367 m/s at 1.5 bar gauge) from the equivalent diameter d_eq = sqrt(4 J / (pi rho_a u_e^2))
//     (1.85 mm), which carries J in ambient air (Thring and Newby's equivalent diameter; for a
//     subsonic outlet d sqrt(rho_e / rho_a)).
//   - incompressible_gauge: the seed's own field is an incompressible RANS at "1.5 bar"; read
//     as gauge, Bernoulli gives u0 = sqrt(2 dp / rho_a) with dp = the gauge pressure (500 m/s),
//     J = 2 dp A (0.60 N).
//   - incompressible_absolute: the same with "1.5 bar" read as absolute: dp = the configured
//     supply pressure minus ambient (48.7 kPa, 285 m/s, 0.20 N). The configured number is
//     then an absolute pressure; it must exceed the ambient one.
// rho_a = p_a / (R T0): the ambient air at the supply's temperature.
//
// An exit_velocity given explicitly overrides the source: u0 as given at the geometric
// diameter, J = rho_a u0^2 A (the source is then named "given_exit_velocity").
#pragma once

namespace sorter::engine {

enum class JetSourceModel {
  kChokedMomentum,
  kSonicAtAmbientDensity,
  kIncompressibleGauge,
  kIncompressibleAbsolute,
};

// "choked_momentum", "sonic_at_ambient_density", "incompressible_gauge", "incompressible_absolute".
const char* JetSourceModelName(JetSourceModel model);

struct JetSupply {
  JetSourceModel model = JetSourceModel::kChokedMomentum;
  double supply_pressure = 1.5e5;   // Pa: gauge, except for kIncompressibleAbsolute (absolute)
  double ambient_pressure = 101325.0;  // Pa
  double supply_temperature = 293.15;  // K
  double outlet_diameter = 1.6e-3;     // m
  double exit_velocity = 0.0;          // m/s; > 0 overrides the model
};

struct JetSource {
  const char* name = "";               // the model's name, or "given_exit_velocity"
  double exit_velocity = 0.0;          // m/s, u0 of the self-similar jet
  double diameter = 0.0;               // m, the diameter the jet starts from (d or d_eq)
  double momentum_flux = 0.0;          // N per outlet
  double ambient_density = 0.0;        // kg/m^3, rho_a
  bool choked = false;                 // the outlet is choked at this supply
};

// REQUIRES: positive finite pressures, temperature and diameter; for kIncompressibleAbsolute
// supply_pressure > ambient_pressure (fluid::ValidateTwinJetConfig checks both).
JetSource ResolveJetSource(const JetSupply& supply);

// Exit speed of air from a supply at `gauge` Pa above `ambient` Pa and total temperature
// `t0` K: sonic when choked, isentropic otherwise.
double OutletExitVelocity(double gauge, double ambient, double t0);

}  // namespace sorter::engine
