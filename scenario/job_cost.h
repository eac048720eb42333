// What a job will cost, estimated from the compiled run configs before it is queued
// (DESIGN.md §6 "Cost"): quotas and server ceilings are set in these units, for every run
// kind and every point of a sweep, so that no field can make a job unbounded unnoticed.
//
// The units:
//  - sphere_steps: sum over DEM steps of the spheres in the scene, over every run the job
//    makes (every point of a transport, every seed and speed of a calibration experiment,
//    every evaluation budget of a calibration, every rung of a convergence ladder, every
//    point of a sweep). Fed particles count with their estimated residence in the scene.
//  - flight_steps: integrator steps of the 2D trajectory model (adjustment studies and the
//    arrangement a sorting run optimises), every GA evaluation of every representative.
//  - simulated_seconds: sum of simulated time over every run the job makes.
//  - peak_particles: the most particles (clumps) alive at once in any one of its runs.
//  - output_bytes: the expected size of its result file(s).
//
// These are UPPER-END estimates, which is what a quota needs: a GA counts its
// max_generations, a flight its whole kFlightSeconds, a calibration its whole evaluation
// budget, fed particles a conservative time on the belt (job_cost.cc). Measured values of
// finished runs are in the result files (sphere_steps of transport points, scene runs and
// calibration runs), and tests/scenario/job_cost_test.cc compares both.
#pragma once

#include <cstdint>
#include <string>

#include "sorter/v1/scenario.pb.h"
#include "storage/status.h"

namespace sorter::scenario {

struct JobCost {
  double sphere_steps = 0.0;
  double flight_steps = 0.0;
  double simulated_seconds = 0.0;
  int64_t peak_particles = 0;
  int64_t output_bytes = 0;
  int64_t runs = 0;  // engine runs (points, seeds, evaluations, rungs) the estimate sums over

  // Sums of the additive units; the peak is the larger one (runs of a job do not overlap).
  void Add(const JobCost& other);
  // "3.2e9 sphere-steps, 0 flight steps, 25 s simulated, peak 1,204 particles, 12 MB output".
  std::string ToString() const;
};

// The cost of a VALIDATED scenario (scenario_validation.h), any run kind, a sweep summed
// over its points. It compiles the scenario into the engine's configs exactly as the
// worker does (the *_convert.h functions) without reading any file (a mesh or a field
// costs the DEM nothing it estimates). InvalidArgument naming the field when the scenario
// cannot be compiled.
Status EstimateJobCost(const v1::Scenario& scenario, JobCost* out);

}  // namespace sorter::scenario
