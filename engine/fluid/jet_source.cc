#include "engine/fluid/jet_source.h"

#include <cmath>
#include <numbers>

namespace sorter::engine {
namespace {

constexpr double kGamma = 1.4;           // air, ratio of specific heats
constexpr double kGasConstant = 287.05;  // J/(kg K), dry air

double CriticalPressureRatio() { return std::pow(2.0 / (kGamma + 1.0), kGamma / (kGamma - 1.0)); }  // 0.528

// Isentropic expansion from (p0, t0) to p: the speed reached.
double ExpandedSpeed(double p0, double p, double t0) {
  const double t = t0 * std::pow(p / p0, (kGamma - 1.0) / kGamma);
  return std::sqrt(2.0 * kGamma / (kGamma - 1.0) * kGasConstant * (t0 - t));
}

}  // namespace

const char* JetSourceModelName(JetSourceModel model) {
  switch (model) {
    case JetSourceModel::kChokedMomentum: return "choked_momentum";
    case JetSourceModel::kSonicAtAmbientDensity: return "sonic_at_ambient_density";
    case JetSourceModel::kIncompressibleGauge: return "incompressible_gauge";
    case JetSourceModel::kIncompressibleAbsolute: return "incompressible_absolute";
  }
  return "unknown";
}

double OutletExitVelocity(double gauge, double ambient, double t0) {
  const double p0 = ambient + gauge;
  if (ambient / p0 <= CriticalPressureRatio()) return std::sqrt(kGamma * kGasConstant * t0 * 2.0 / (kGamma + 1.0));
  return ExpandedSpeed(p0, ambient, t0);
}

JetSource ResolveJetSource(const JetSupply& s) {
  JetSource out;
  const double pa = s.ambient_pressure, t0 = s.supply_temperature, d = s.outlet_diameter;
  const double area = 0.25 * std::numbers::pi * d * d;
  out.ambient_density = pa / (kGasConstant * t0);
  const double rho_a = out.ambient_density;
  const double p0_gauge_reading = pa + s.supply_pressure;
  out.choked = s.model != JetSourceModel::kIncompressibleAbsolute && s.model != JetSourceModel::kIncompressibleGauge &&
               pa / p0_gauge_reading <= CriticalPressureRatio();
  out.diameter = d;
  if (s.exit_velocity > 0.0) {
    out.name = "given_exit_velocity";
    out.exit_velocity = s.exit_velocity;
    out.momentum_flux = rho_a * s.exit_velocity * s.exit_velocity * area;
    return out;
  }
  out.name = JetSourceModelName(s.model);
  switch (s.model) {
    case JetSourceModel::kSonicAtAmbientDensity: {
      out.exit_velocity = OutletExitVelocity(s.supply_pressure, pa, t0);
      out.momentum_flux = rho_a * out.exit_velocity * out.exit_velocity * area;
      break;
    }
    case JetSourceModel::kChokedMomentum: {
      const double p0 = p0_gauge_reading;
      if (out.choked) {
        const double t_star = t0 * 2.0 / (kGamma + 1.0);
        const double p_star = p0 * CriticalPressureRatio();
        const double u_star = std::sqrt(kGamma * kGasConstant * t_star);
        const double rho_star = p_star / (kGasConstant * t_star);
        out.momentum_flux = rho_star * u_star * u_star * area + (p_star - pa) * area;
      } else {
        const double u_e = ExpandedSpeed(p0, pa, t0);
        const double t_e = t0 - u_e * u_e * (kGamma - 1.0) / (2.0 * kGamma * kGasConstant);
        out.momentum_flux = pa / (kGasConstant * t_e) * u_e * u_e * area;
      }
      out.exit_velocity = ExpandedSpeed(p0, pa, t0);
      out.diameter = std::sqrt(4.0 * out.momentum_flux / (std::numbers::pi * rho_a * out.exit_velocity * out.exit_velocity));
      break;
    }
    case JetSourceModel::kIncompressibleGauge:
    case JetSourceModel::kIncompressibleAbsolute: {
      const double dp = s.model == JetSourceModel::kIncompressibleGauge ? s.supply_pressure : s.supply_pressure - pa;
      out.exit_velocity = std::sqrt(2.0 * dp / rho_a);
      out.momentum_flux = 2.0 * dp * area;
      break;
    }
  }
  return out;
}

}  // namespace sorter::engine
