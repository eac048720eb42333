// One particle's flight from the belt edge through the jet to the reject opening in the
// 2D adjustment model (PHYSICS.md §6, seed eqs. 13-14):
//
//     m dv/dt = 1/2 rho c_D A |u - v| (u - v) + m g
//
// The flight alternates between two kinds of segment:
//  - coupled: inside the jet's coupling region while the valve is open (or everywhere, when
//    air drag in free flight is switched on); integrated with the chosen integrator, steps
//    clipped to the valve's switching times, events (leaving the region, crossing the
//    opening line, reaching the floor) located by bisection on the step size so that the
//    integrator's order is not spoiled by the discontinuity at the region's edge;
//  - ballistic: everywhere else when free-flight drag is off (the seed's §3.1.1
//    assumption); the parabola is exact, so it is evaluated in closed form, and the next
//    event (entering the jet, crossing the opening line, the floor) is found on it.
// The result is where and how the particle crosses the line of the reject opening.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "engine/adjust/integrators.h"
#include "engine/adjust/sorter_geometry_2d.h"
#include "engine/fluid/twin_jet.h"

namespace sorter::engine {

struct IntegrationSettings {
  Integrator integrator = Integrator::kForwardEuler;
  double time_step = 1e-4;            // s: the fixed step, or the first trial step (adaptive)
  double relative_tolerance = 1e-6;   // adaptive only
  double absolute_tolerance = 1e-9;   // adaptive only; m and m/s alike
};

struct FlightPhysics {
  double air_density = 1.2;           // kg/m^3
  double drag_coefficient = 1.0;      // c_D, held constant in the 2D model (seed §5.1.1)
  double gravity = 9.81;              // m/s^2, acting along -z
  bool air_drag_in_free_flight = false;  // seed §3.1.1 neglects it; eqs. 13-14 have it
  double floor_z = -0.5;              // m: a particle below this height is finished
  double max_flight_time = 1.0;       // s
};

struct Particle2D {
  double mass = 0.0;                  // kg
  double area = 0.0;                  // m^2, projection area seen by the air
};

struct FlightSetup {
  const JetSlice2D* jet = nullptr;
  double jet_open_time = 0.0;         // s after leaving the belt edge
  double jet_close_time = std::numeric_limits<double>::infinity();
  OpeningLine opening;
  Eigen::Vector2d start_position = Eigen::Vector2d::Zero();
  Eigen::Vector2d start_velocity = Eigen::Vector2d::Zero();
};

struct FlightResult {
  bool crossed_opening_line = false;  // crossed the (infinite) opening line from the front
  double time = 0.0;                  // s, at the crossing (or at the end)
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  double opening_coordinate = 0.0;    // m from P0 along the opening (condition II)
  double crossing_angle_deg = 0.0;    // between path and opening, 0..180 (condition III)
  bool deflected = false;             // spent time in an open jet
  long steps = 0;                     // integrator steps, including event location
  bool numerical_failure = false;     // NaN/Inf met; the flight stopped there
};

// `path`, when given, receives positions along the flight for plots and tests.
FlightResult Fly(const Particle2D& particle, const FlightSetup& setup, const FlightPhysics& physics,
                 const IntegrationSettings& integration, std::vector<Eigen::Vector2d>* path = nullptr);

// The drag-free parabola from the belt edge; the "undeflected trajectory".
struct Parabola {
  Eigen::Vector2d p0, v0;
  double g;
  Eigen::Vector2d At(double t) const { return {p0.x() + v0.x() * t, p0.y() + v0.y() * t - 0.5 * g * t * t}; }
  Eigen::Vector2d VelocityAt(double t) const { return {v0.x(), v0.y() - g * t}; }
  // First t >= t_from at which the height is z (the falling branch), or +inf.
  double TimeAtHeight(double z, double t_from) const;
};

// First time in [t_from, t_to] at which the parabola is inside the jet's coupling region
// (+inf if never). Probed finely, then refined by bisection to ~1e-12 s.
double FirstEntryIntoJet(const Parabola& path, const JetSlice2D& jet, double t_from, double t_to);

}  // namespace sorter::engine
