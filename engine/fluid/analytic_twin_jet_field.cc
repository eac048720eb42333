#include "engine/fluid/analytic_twin_jet_field.h"

#include <cassert>
#include <cmath>
#include <string>

namespace sorter::engine::fluid {
namespace {

constexpr double kLn2 = 0.69314718055994530942;

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

EngineError ValidateTwinJetConfig(const TwinJetConfig& c, const char* prefix) {
  const std::string p = std::string(prefix) + ".";
  if (!Positive(c.outlet_diameter)) return EngineError::Invalid(p + "outlet_diameter: must be > 0 m");
  if (!std::isfinite(c.outlet_spacing) || c.outlet_spacing < 0.0)
    return EngineError::Invalid(p + "outlet_spacing: must be >= 0 m");
  if (!Positive(c.decay_constant)) return EngineError::Invalid(p + "decay_constant: must be > 0");
  if (!Positive(c.spread_rate)) return EngineError::Invalid(p + "spread_rate: must be > 0");
  if (!std::isfinite(c.virtual_origin)) return EngineError::Invalid(p + "virtual_origin: must be finite");
  if (!Positive(c.field_length)) return EngineError::Invalid(p + "field_length: must be > 0 m");
  if (!(c.cutoff_fraction > 0.0 && c.cutoff_fraction < 1.0))
    return EngineError::Invalid(p + "cutoff_fraction: must be in (0, 1)");
  if (!std::isfinite(c.exit_velocity) || c.exit_velocity < 0.0)
    return EngineError::Invalid(p + "exit_velocity: must be >= 0 m/s (0 = from the pressures)");
  if (c.exit_velocity == 0.0) {
    if (!Positive(c.supply_pressure_gauge))
      return EngineError::Invalid(p + "supply_pressure_gauge: must be > 0 Pa when exit_velocity is 0");
    if (!Positive(c.ambient_pressure)) return EngineError::Invalid(p + "ambient_pressure: must be > 0 Pa");
    if (!Positive(c.supply_temperature)) return EngineError::Invalid(p + "supply_temperature: must be > 0 K");
    if (c.source == JetSourceModel::kIncompressibleAbsolute && !(c.supply_pressure_gauge > c.ambient_pressure))
      return EngineError::Invalid(p + "supply_pressure_gauge: the incompressible_absolute source reads it as an "
                                      "absolute pressure, so it must exceed ambient_pressure");
  }
  return EngineError::Ok();
}

EngineError AnalyticTwinJetField::Create(const TwinJetConfig& config,
                                         std::shared_ptr<const AnalyticTwinJetField>* out) {
  if (EngineError e = ValidateTwinJetConfig(config); !e.ok()) return e;
  *out = std::make_shared<const AnalyticTwinJetField>(config);
  return EngineError::Ok();
}

AnalyticTwinJetField::AnalyticTwinJetField(const TwinJetConfig& config)
    : jet_(config), spacing_(config.outlet_spacing) {
  assert(ValidateTwinJetConfig(config).ok());
}

double AnalyticTwinJetField::MaxSpeed() const { return std::sqrt(2.0) * jet_.exit_velocity(); }

double AnalyticTwinJetField::Speed(double s, double y, double n) const {
  const double rh = jet_.HalfWidth(s);
  const double g = -kLn2 / (rh * rh);
  const double half = 0.5 * spacing_;
  const double dy1 = y - half, dy2 = y + half;
  const double e1 = std::exp(g * (dy1 * dy1 + n * n));
  const double e2 = std::exp(g * (dy2 * dy2 + n * n));
  return jet_.CentrelineSpeedSingle(s) * std::sqrt(e1 * e1 + e2 * e2);
}

bool AnalyticTwinJetField::Velocity(const Eigen::Vector3d& p, Eigen::Vector3d* u) const {
  const double s = p.x(), y = p.y(), n = p.z();
  if (!(s >= 0.0 && s <= jet_.field_length())) return false;
  const double half = 0.5 * spacing_;
  // Distance to the nearer outlet's axis: the outlets sit at y = -half and y = +half.
  const double dy = std::abs(y) - half;
  const double reach = jet_.cutoff_factor() * jet_.HalfWidth(s);
  if (dy * dy + n * n > reach * reach) return false;
  *u = Eigen::Vector3d(Speed(s, y, n), 0.0, 0.0);
  return true;
}

Aabb AnalyticTwinJetField::LocalBounds() const {
  // r_h grows with s (S > 0), so the region is widest at s = L.
  const double reach = jet_.cutoff_factor() * jet_.HalfWidth(jet_.field_length());
  const double half = 0.5 * spacing_;
  Aabb box;
  box.min = Eigen::Vector3d(0.0, -half - reach, -reach);
  box.max = Eigen::Vector3d(jet_.field_length(), half + reach, reach);
  return box;
}

}  // namespace sorter::engine::fluid
