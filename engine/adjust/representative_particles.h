// The representative particles of a material for the 2D model (PHYSICS.md §6, seed §5.1.1):
// `mass_count` masses (default 6, log-spaced from mass_min to mass_max), each with a smallest
// and a largest projection area, so 12 per material. Two pairings of mass and area:
//
//  - envelope (default, the seed's): every mass with the MATERIAL's smallest and largest
//    area, A_min and A_max of seed Tab. 3. "The use of extreme combinations of mass and
//    projection area assures that all particles hit the containers": the heavy mass with the
//    small area is the hardest particle to deflect there can be, the light mass with the
//    large area the easiest. No real fragment is 8e-4 kg with 1.45e-5 m^2; the pair is a
//    design margin, and it is what sets the seed's long pulses and its by-catch.
//  - physical: each mass with the areas its own shapes show. Until a clump library is given
//    the pairing follows a power law fitted through the extremes of seed Tab. 3,
//        A_nominal(m) = A_min (m / m_min)^k,   k = ln(A_max / A_min) / ln(m_max / m_min),
//    (k = 0.30 for sand-lime brick, 0.42 for brick: below the 2/3 of geometrically similar
//    shapes, because the light fragments are flakes), and the orientation spread of one
//    particle is a factor `area_orientation_ratio` between its largest and smallest
//    projection, centred geometrically on A_nominal and clipped to [A_min, A_max]. It
//    shortens the pulse (about 2.3x for sand-lime brick) and with it changes the valve
//    statistics; an earlier version made it the default, which measured against the seed was
//    the wrong choice.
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

enum class RepresentativePairing { kEnvelope, kPhysical };
const char* RepresentativePairingName(RepresentativePairing pairing);  // "envelope", "physical"

struct MaterialSpec {
  std::string name;
  double density = 2500.0;         // kg/m^3
  bool reject = false;             // sorting class
  double mass_min = 0.0, mass_max = 0.0;                        // kg (seed Tab. 3)
  double projection_area_min = 0.0, projection_area_max = 0.0;  // m^2 (seed Tab. 3)
  double area_orientation_ratio = 1.6;  // largest / smallest projection of one particle
  int mass_count = 6;
  RepresentativePairing pairing = RepresentativePairing::kEnvelope;
  // When not empty, used as given instead of the generated set.
  std::vector<RepresentativeParticle> representatives;
  // (belt velocity, mean particle velocity at the belt edge) in m/s, ascending belt
  // velocity; empty means the particles move with the belt (seed §5.1.1 assumption 1).
  std::vector<std::pair<double, double>> particle_velocity_curve;
};

std::vector<RepresentativeParticle> RepresentativeParticles(const MaterialSpec& material);
// `count` masses log-spaced over [mass_min, mass_max], each with [area_min, area_max]: the
// envelope pairing, also of a clump library's extremes (the sorting run's own optimisation).
std::vector<RepresentativeParticle> EnvelopeParticles(double mass_min, double mass_max, double area_min,
                                                      double area_max, int count);
// Two flight particles (smallest, largest area) per representative mass.
std::vector<Particle2D> FlightParticles(const std::vector<RepresentativeParticle>& reps);
double ParticleVelocity(const MaterialSpec& material, double belt_velocity);

}  // namespace sorter::engine
