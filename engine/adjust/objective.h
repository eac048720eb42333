// The objective of the adjustment optimiser (seed eq. 15, PHYSICS.md §6):
//
//   f = sum_i [ w1 |I - 3 cm| + w2 |II_i - l_c/2| + w3 |III_i - 90 deg| + w4 IV ]  + penalties
//
//   I    distance from the outlet at which the undeflected path crosses the jet axis
//        (our reading of "distance particle-outlet at activation" for a permanently open
//        jet, where activation has no instant; it is the same for all 12 particles);
//   II   where the deflected path crosses the reject opening, measured from P0;
//   III  angle between the deflected path and the opening there;
//   IV   the activation duration.
// Stage O.1 moves the geometry with the jet permanently open (w4 = 0); stage O.2 moves
// the timing on that geometry (w1 = w2 = w3 = 0), with every path required to cross the
// opening at least `opening_margin` inside its edges, since minimising the duration alone
// pushes one path onto an edge and would make the 3D run fragile.
//
// Constraints, as penalties: the reject container keeps `clearance` from the undeflected
// path and from the accept container, and the undeflected path passes at least
// `clearance` above the outlet (accept particles must not hit the nozzle bar).
#pragma once

#include <memory>
#include <vector>

#include "engine/adjust/flight_2d.h"
#include "engine/adjust/sorter_geometry_2d.h"
#include "engine/fluid/twin_jet.h"

namespace sorter::engine {

struct ObjectiveWeights {
  double distance = 1.0 / 0.01;    // w1, 1/m: 1 cm off the target distance counts 1
  double crossing = 1.0 / 0.0293;  // w2, 1/m: half an opening off its centre counts 1
  double angle = 1.0 / 90.0;       // w3, 1/deg
  double duration = 1.0 / 0.01;    // w4, 1/s: 10 ms of activation counts 1
};

// Penalties are in the objective's normalised units; each dominates any attainable sum of
// the weighted terms so that the optimiser treats them as constraints.
struct ObjectivePenalties {
  double miss = 100.0;             // per path that does not cross the opening (window)
  double miss_per_metre = 1e4;     // grows with the distance outside the window
  double infeasible = 1000.0;      // geometry violates a constraint
  double infeasible_per_metre = 1e5;
};

struct AdjustmentModel {
  TwinJet jet{TwinJetConfig{}};
  // The single-nozzle field the 3D run blows, when it is not the analytic `jet` (an imported
  // grid): its y = 0 slice is flown instead (twin_jet.h JetSlice2D). Null = analytic.
  std::shared_ptr<const fluid::SingleNozzleField> field;
  FlightPhysics physics;
  IntegrationSettings integration;
  NozzlePlacement nozzle;              // initial arrangement
  RejectContainerPlacement reject;     // initial arrangement
  AcceptContainerPlacement accept;
  ObjectiveWeights weights;
  ObjectivePenalties penalties;
  double target_outlet_distance = 0.03;  // m, condition I (seed)
  double clearance = 0.005;              // m
  double opening_margin = 0.005;         // m, O.2 window inside each opening edge
  std::vector<Particle2D> particles;
  double particle_velocity = 1.0;        // m/s leaving the belt edge, horizontal
  // m, height of the centre of mass above the belt surface at the edge. 0 in the seed's
  // model; the 3D sorting run sets the height at which its particles ride (half their
  // smallest dimension), so that the paths it optimises are the ones it flies.
  double start_height = 0.0;
};

struct GeometryDelta {
  double d_alpha_deg = 0.0;   // reject opening angle
  double d_beta_deg = 0.0;    // jet angle
  double d_x_c = 0.0;         // m, reject pivot
  double d_x_n = 0.0;         // m, nozzle outlet
};

struct Timing {
  double duration = 0.0;      // s, Delta t
  double offset = 0.0;        // s, tau: from reaching the jet's edge to opening the valve
};

// The sorting stage placed for one geometry, with what does not depend on the particle.
struct PlacedSorter {
  NozzlePlacement nozzle;
  RejectContainerPlacement reject;
  JetSlice2D jet;
  OpeningLine opening;
  bool reaches_jet = false;
  double edge_time = 0.0;      // s, undeflected path enters the coupling region
  double edge_x = 0.0;         // m, x_E
  bool crosses_axis = false;
  double axis_distance = 0.0;  // m, condition I
  double accept_x = 0.0;       // m, accept opening centre: where the undeflected path reaches it
  double violation = 0.0;      // m, total clearance shortfall (0 = feasible)
};

PlacedSorter PlaceSorter(const AdjustmentModel& model, const GeometryDelta& delta);

struct Evaluation {
  double objective = 0.0;
  double penalty = 0.0;         // part of objective
  double term_distance = 0.0;   // m, |I - target|
  double term_crossing = 0.0;   // m, mean |II - l_c/2| over paths that cross
  double term_angle = 0.0;      // deg, mean |III - 90|
  double term_duration = 0.0;   // s
  int crossed = 0;              // paths crossing the opening segment itself
  int in_window = 0;            // paths crossing inside the margin window
  long steps = 0;               // integrator steps spent
  bool numerical_failure = false;
  int failed_particle = -1;     // the first flight that met NaN/Inf: index into model.particles
  double failure_time = 0.0;    // s after leaving the belt edge, where that flight stopped
};

// O.1: jet permanently open.
Evaluation EvaluateGeometry(const AdjustmentModel& model, const PlacedSorter& placed);
// O.2: jet open during [edge_time + offset, edge_time + offset + duration].
Evaluation EvaluateTiming(const AdjustmentModel& model, const PlacedSorter& placed, const Timing& timing);

// Mean angle (deg) between each flight's velocity where it ended and the undeflected
// path's velocity at the same instant.
double MeanDeflectionAngleDeg(const AdjustmentModel& model, const std::vector<FlightResult>& flights);

// The flights behind an evaluation (for tables, plots and tests). `timing` null = O.1.
std::vector<FlightResult> FlyAll(const AdjustmentModel& model, const PlacedSorter& placed, const Timing* timing,
                                 std::vector<std::vector<Eigen::Vector2d>>* paths = nullptr);

}  // namespace sorter::engine
