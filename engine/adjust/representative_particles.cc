#include "engine/adjust/representative_particles.h"

#include <algorithm>
#include <cmath>

namespace sorter::engine {

const char* RepresentativePairingName(RepresentativePairing pairing) {
  return pairing == RepresentativePairing::kEnvelope ? "envelope" : "physical";
}

std::vector<RepresentativeParticle> EnvelopeParticles(double mass_min, double mass_max, double area_min,
                                                      double area_max, int count) {
  std::vector<RepresentativeParticle> reps;
  const int n = std::max(1, count);
  const double log_mass_span = mass_max > mass_min ? std::log(mass_max / mass_min) : 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = n == 1 ? 0.5 : static_cast<double>(i) / (n - 1);
    reps.push_back({mass_min * std::exp(u * log_mass_span), area_min, area_max});
  }
  return reps;
}

std::vector<RepresentativeParticle> RepresentativeParticles(const MaterialSpec& m) {
  if (!m.representatives.empty()) return m.representatives;
  if (m.pairing == RepresentativePairing::kEnvelope)
    return EnvelopeParticles(m.mass_min, m.mass_max, m.projection_area_min, m.projection_area_max, m.mass_count);
  std::vector<RepresentativeParticle> reps;
  const int n = std::max(1, m.mass_count);
  const double log_mass_span = std::log(m.mass_max / m.mass_min);
  const double k = log_mass_span > 0.0 ? std::log(m.projection_area_max / m.projection_area_min) / log_mass_span : 0.0;
  const double half_spread = std::sqrt(m.area_orientation_ratio);
  for (int i = 0; i < n; ++i) {
    const double u = n == 1 ? 0.5 : static_cast<double>(i) / (n - 1);
    const double mass = m.mass_min * std::exp(u * log_mass_span);
    const double nominal = log_mass_span > 0.0 ? m.projection_area_min * std::pow(mass / m.mass_min, k)
                                               : std::sqrt(m.projection_area_min * m.projection_area_max);
    RepresentativeParticle r;
    r.mass = mass;
    r.projection_area_min = std::clamp(nominal / half_spread, m.projection_area_min, m.projection_area_max);
    r.projection_area_max = std::clamp(nominal * half_spread, m.projection_area_min, m.projection_area_max);
    reps.push_back(r);
  }
  return reps;
}

std::vector<Particle2D> FlightParticles(const std::vector<RepresentativeParticle>& reps) {
  std::vector<Particle2D> out;
  for (const auto& r : reps) {
    out.push_back({r.mass, r.projection_area_min});
    out.push_back({r.mass, r.projection_area_max});
  }
  return out;
}

double ParticleVelocity(const MaterialSpec& m, double belt_velocity) {
  const auto& c = m.particle_velocity_curve;
  if (c.empty()) return belt_velocity;
  if (belt_velocity <= c.front().first) return c.front().second;
  if (belt_velocity >= c.back().first) return c.back().second;
  for (size_t i = 1; i < c.size(); ++i) {
    if (belt_velocity <= c[i].first) {
      const double w = (belt_velocity - c[i - 1].first) / (c[i].first - c[i - 1].first);
      return c[i - 1].second + w * (c[i].second - c[i - 1].second);
    }
  }
  return c.back().second;
}

}  // namespace sorter::engine
