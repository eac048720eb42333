// What a convergence run is told: one subject (a scene) and its ladder of steps. Plain
// structs; the worker maps the service's ConvergenceRun onto them.
#pragma once

#include <vector>

#include "engine/adjust/adjustment_study.h"
#include "engine/sorting/run/sorting_config.h"

namespace sorter::engine::convergence {

enum class Subject { kFlight2D, kEjection, kCollision, kSorting };
const char* SubjectName(Subject s);

// The 2D adjustment model's single-particle flight through the jet (PHYSICS.md §6): the
// adjustment study's own work-precision code path (RunWorkPrecision) on the initial
// arrangement (no optimiser) with the given pulse. Ladder, integrators and timing repeats
// are study.work_precision's; the reference is its Dormand-Prince run at 1e-12.
struct Flight2DSubject {
  AdjustmentStudyConfig study;
  double activation_duration = 5e-3;  // s, Delta t (about the seed's optimised 4.4 ms)
  double activation_offset = 0.0;     // s, tau after reaching the jet's edge
};

// One clump leaving the belt edge at the belt velocity and flying through a permanently
// open nozzle bar in the 3D engine, no walls (so no contacts): its state at flight_time.
// The sorting config supplies the belt velocity, the materials' templates, the jet, the
// bar, the air, the drag area and the DEM settings (its time_step is replaced by each rung).
struct EjectionSubject {
  sorting::SortingRunConfig sorting;
  int material = 0;                 // index into sorting.materials
  int template_index = 0;           // into that material's library
  double flight_time = 0.08;        // s after leaving the edge
  std::vector<double> time_steps{2e-5, 1e-5, 5e-6, 2.5e-6, 1.25e-6};  // s, coarsest first
  double reference_refinement = 8;  // the reference run's step is the finest / this
};

enum class CollisionGeometry { kSphereSphere, kSpherePlate };

// A head-on collision without gravity and friction: two equal spheres, or a sphere and a
// fixed plate, through the DEM world's contact law; the measured COR (separation speed /
// approach speed) against the analytic e the law is parameterised with.
struct CollisionSubject {
  CollisionGeometry geometry = CollisionGeometry::kSphereSphere;
  double radius = 5e-3;             // m
  double density = 2500.0;          // kg/m^3
  double impact_velocity = 1.0;     // m/s, closing speed
  double restitution = 0.5;         // e of the pair
  dem::DemSettings dem;             // contact law and t_c; time_step replaced by each rung
  std::vector<double> steps_per_contact{10, 20, 40, 80, 160, 320};  // t_c / dt, ascending
};

// A short sorting run at each DEM step: TNR, TPR, the mean belt-edge velocity. Reference:
// the finest step's run (its own errors are zero by construction).
struct SortingSubject {
  sorting::SortingRunConfig sorting;
  std::vector<double> time_steps{2.5e-5, 1.25e-5, 6.25e-6};  // s, coarsest first
};

struct ConvergenceConfig {
  Subject subject = Subject::kFlight2D;
  Flight2DSubject flight_2d;
  EjectionSubject ejection;
  CollisionSubject collision;
  SortingSubject sorting;
  int timing_repeats = 1;           // best-of-N wall time (the DEM subjects; flight_2d has its own)
};

}  // namespace sorter::engine::convergence
