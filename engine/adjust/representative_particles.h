// The representative particles of a material for the 2D model (PHYSICS.md §6, seed §5.1.1):
// `mass_count` masses (default 6), each with the smallest and the largest projection area a
// particle of that mass shows, so 12 per material.
//
// Until the clump library exists, the pairing of mass and area follows a power law fitted
// through the extremes of seed Tab. 3,
//     A_nominal(m) = A_min (m / m_min)^k,   k = ln(A_max / A_min) / ln(m_max / m_min),
// (k = 0.30 for sand-lime brick, 0.42 for brick: below the 2/3 of geometrically similar
// shapes, because the light fragments are flakes), and the orientation spread of one
// particle is a factor `area_orientation_ratio` between its largest and smallest
// projection, centred geometrically on A_nominal and clipped to [A_min, A_max]. Pairing the
// material-wide extremes instead (8e-4 kg with 1.45e-5 m^2) would describe no real particle.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "engine/adjust/flight_2d.h"

namespace sorter::engine {

struct RepresentativeParticle {
  double mass = 0.0;               // kg
  double projection_area_min = 0.0;  // m^2
  double projection_area_max = 0.0;  // m^2
};

struct MaterialSpec {
  std::string name;
  double density = 2500.0;         // kg/m^3
  bool reject = false;             // sorting class
  double mass_min = 0.0, mass_max = 0.0;                        // kg (seed Tab. 3)
  double projection_area_min = 0.0, projection_area_max = 0.0;  // m^2 (seed Tab. 3)
  double area_orientation_ratio = 1.6;  // largest / smallest projection of one particle
  int mass_count = 6;
  // When not empty, used as given instead of the generated set.
  std::vector<RepresentativeParticle> representatives;
  // (belt velocity, mean particle velocity at the belt edge) in m/s, ascending belt
  // velocity; empty means the particles move with the belt (seed §5.1.1 assumption 1).
  std::vector<std::pair<double, double>> particle_velocity_curve;
};

std::vector<RepresentativeParticle> RepresentativeParticles(const MaterialSpec& material);
// Two flight particles (smallest, largest area) per representative mass.
std::vector<Particle2D> FlightParticles(const std::vector<RepresentativeParticle>& reps);
double ParticleVelocity(const MaterialSpec& material, double belt_velocity);

}  // namespace sorter::engine
