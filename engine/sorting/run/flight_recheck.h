// The discretisation part of a sorting run's error budget: a sample of the particles that
// left the belt is flown again, each alone, from the state it had when it had fully
// cleared the belt edge, through the same jets (the run's nozzle log replayed) into the
// same containers, once at the run's step and once at half of it. Particles whose fate
// differs between the two are the ones the step decides; their share, with its Wilson
// interval, bounds how much the rates can move when the step is halved. Where the fates
// agree, the shift of the point where the centre crossed its opening measures the
// trajectory error.
//
// Alone means without the other particles: the flight at the run's step also shows how
// often collisions in flight (not the step) changed a fate (interaction_changes), which
// is why the comparison is alone-against-alone rather than against the full run. The
// roll-off over the edge itself is not rechecked: the sample starts in free flight.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "engine/core/engine_error.h"
#include "engine/dem/world/dem_model.h"
#include "engine/fluid/nozzle_bar.h"
#include "engine/sorting/rates/particle_fate.h"
#include "engine/sorting/run/container_capture.h"
#include "engine/sorting/run/sorting_config.h"
#include "engine/sorting/run/sorting_shapes.h"
#include "engine/sorting/valves/valve_command.h"

namespace sorter::engine::sorting {

// A particle's state when it had fully cleared the belt edge (centre x > bounding radius).
struct FlightStart {
  uint32_t id = 0;
  int shape = 0;
  double time = 0.0;  // s
  Eigen::Vector3d position = Eigen::Vector3d::Zero(), velocity = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d body_rate = Eigen::Vector3d::Zero();
  Fate run_fate = Fate::kInFlight;  // what the full run decided
};

// What the sampled particles fly through; nothing owned.
struct FlightScene {
  const SortingRunConfig* config = nullptr;
  const SortingShapes* shapes = nullptr;
  const ContainerCapture* capture = nullptr;
  const fluid::NozzleBar* bar = nullptr;          // null: the run never built its jets
  const std::vector<ValveCommand>* log = nullptr;  // the run's nozzle log, in issue order
};

// Flies every start in `sample` alone at the run's step and at half of it. `full_step` is
// the run's model; the half-step model is built here.
EngineError RecheckFlights(const FlightScene& scene, const dem::DemModel& full_step,
                           const std::vector<FlightStart>& sample, SortingErrorBudget* out);

}  // namespace sorter::engine::sorting
