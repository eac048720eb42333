#include "engine/sorting/detection/tracker_config.h"

#include <algorithm>
#include <cstdio>
#include <string>

namespace sorter::engine::sorting {
namespace {

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

TrackerConfig DefaultTrackerConfig(const DetectionNoise& camera_noise) {
  TrackerConfig c;
  c.measurement_sigma = std::max(camera_noise.position_sigma, kMeasurementSigmaFloor);
  return c;
}

double MinimumFrameRate(double camera_length, double max_particle_velocity, int frames) {
  return static_cast<double>(frames) * max_particle_velocity / camera_length;
}

EngineError ValidateTrackerConfig(const TrackerConfig& c) {
  if (!(c.x_detect <= 0.0)) return EngineError::Invalid("sorting.tracking.x_detect: must be <= 0 (on the belt)");
  if (!(c.camera_length > 0.0)) return EngineError::Invalid("sorting.tracking.camera_length: must be > 0");
  if (!(c.x_activation > 0.0)) {
    return EngineError::Invalid("sorting.tracking.x_activation: must be > 0 (after the belt edge)");
  }
  if (!(c.max_particle_velocity > 0.0)) {
    return EngineError::Invalid("sorting.tracking.max_particle_velocity: must be > 0");
  }
  if (!(c.measurement_sigma >= kMeasurementSigmaFloor)) {
    return EngineError::Invalid("sorting.tracking.measurement_sigma: must be >= " + Number(kMeasurementSigmaFloor) +
                                " m");
  }
  if (!(c.process_noise > 0.0)) return EngineError::Invalid("sorting.tracking.process_noise: must be > 0");
  if (!(c.process_noise_along >= 0.0)) {
    return EngineError::Invalid("sorting.tracking.process_noise_along: must be >= 0 (0 = process_noise)");
  }
  if (!(c.prior_velocity_sigma > 0.0)) {
    return EngineError::Invalid("sorting.tracking.prior_velocity_sigma: must be > 0");
  }
  if (!(c.gate > 0.0)) return EngineError::Invalid("sorting.tracking.gate: must be > 0");
  if (c.confirm_hits < 1) return EngineError::Invalid("sorting.tracking.confirm_hits: must be >= 1");
  if (c.max_missed < 1) return EngineError::Invalid("sorting.tracking.max_missed: must be >= 1");
  const int frames = std::max(2, c.confirm_hits);
  const double minimum = MinimumFrameRate(c.camera_length, c.max_particle_velocity, frames);
  if (!(c.frame_rate >= minimum)) {
    return EngineError::Invalid("sorting.tracking.frame_rate: " + Number(c.frame_rate) +
                                " Hz is too low to see a particle " + std::to_string(frames) + " times in the " +
                                Number(c.camera_length) + " m camera area at " + Number(c.max_particle_velocity) +
                                " m/s: must be at least " + Number(minimum) + " Hz");
  }
  const double lead = c.max_particle_velocity / c.frame_rate;
  if (!(c.x_activation - c.x_detect > lead)) {
    return EngineError::Invalid("sorting.tracking.x_activation: must lie more than " + Number(lead) +
                                " m (one frame at max_particle_velocity) past x_detect");
  }
  return EngineError::Ok();
}

}  // namespace sorter::engine::sorting
