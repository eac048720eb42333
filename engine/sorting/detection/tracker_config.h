// Configuration of the tracking sorting model (PHYSICS.md §5): an area-scan camera takes
// frames at frame_rate over the camera area x in [x_detect - camera_length, x_detect], and a
// multi-target tracker (Tracker) turns its centroids into arrival predictions at x_A.
//
// Defaults and why:
// - frame_rate 200 Hz and camera_length 0.10 m: as PHYSICS.md §5 (the TrackSort setup);
//   x_detect 0: the area is the last 0.10 m of the belt.
// - measurement_sigma: the camera's position noise (DetectionNoise::position_sigma), but
//   never below kMeasurementSigmaFloor = 0.1 mm, about one pixel of a camera resolving the
//   0.14 m belt with 1400 pixels. With perfect detection R = 0 would make the filter trust
//   every centroid absolutely (gain 1, a singular innovation covariance), while the centroid
//   of a tumbling, irregular particle wanders by more than that between frames.
// - process_noise q = 0.01 m^2/s^3 (white acceleration): the velocity diffuses by
//   sqrt(q T), about 0.03 m/s over the T = 83 ms a particle at 1.2 m/s spends in a 0.10 m
//   area (0.007 m/s per 5 ms frame). Our choice: by the belt's last decimetre friction has
//   mostly brought the particles to their edge velocity, which differs between particles
//   by far more (the spread the line scan cannot see) than it changes along the way.
//   Larger q follows changes (collisions, slip) faster and averages the noise less.
// - gate 9.21: the chi-square 99 % quantile for 2 degrees of freedom (the squared
//   Mahalanobis distance of the 2D innovation).
// - tracks start with the prior velocity (prior_vx, 0), sd 0.5 m/s: a new track's gate
//   stays a few mm wide after one frame, which matters in dense feeds; kZeroVelocity starts
//   at (0, 0) with sd max_particle_velocity instead (no prior knowledge, wide first gate).
//   Set prior_vx to v̄ of a transport study at the run's belt velocity, as for line_scan.
// - confirm_hits 2, max_missed 3: a track is confirmed on its second hit and dropped after
//   three consecutive frames without one.
// - ExtentRule::kMean: the track's y-extent is the mean of its measured extents, the same
//   quantity the line scan measures once, with less noise (kMax is the cautious option: it
//   widens the nozzle choice).
#pragma once

#include "engine/core/engine_error.h"
#include "engine/sorting/detection/detection_noise.h"

namespace sorter::engine::sorting {

inline constexpr double kMeasurementSigmaFloor = 1e-4;  // m

enum class TrackStart {
  kVelocityPrior,  // (prior_vx, 0), sd prior_velocity_sigma
  kZeroVelocity,   // (0, 0), sd max_particle_velocity
};

enum class ExtentRule {
  kMean,  // mean of the track's measured y-extents
  kMax,   // largest of them
};

struct TrackerConfig {
  // Camera and prediction geometry.
  double x_detect = 0.0;               // m, <= 0: downstream end of the camera area
  double camera_length = 0.10;         // m, > 0
  double x_activation = 0.03;          // m, > 0: x_A, from the adjustment table
  double frame_rate = 200.0;           // Hz, >= MinimumFrameRate (see ValidateTrackerConfig)
  double max_particle_velocity = 3.0;  // m/s, > 0: the fastest particle expected (above
                                       // the study's top belt velocity, 2.9 m/s)
  // Filter.
  double measurement_sigma = kMeasurementSigmaFloor;  // m, >= kMeasurementSigmaFloor
  double process_noise = 0.01;                        // m^2/s^3, > 0: q
  // m^2/s^3, >= 0: q along the belt (x) when it differs; 0 = process_noise. The sorting
  // run sets it (sorting_setup.cc TrackerConfigFor): particles still slipping on the belt
  // accelerate along it, not across it.
  double process_noise_along = 0.0;
  TrackStart start = TrackStart::kVelocityPrior;
  double prior_vx = 1.2;                              // m/s: v̄
  double prior_velocity_sigma = 0.5;                  // m/s, > 0, in each component
  // Association and track management.
  double gate = 9.21;       // squared Mahalanobis distance, > 0
  int confirm_hits = 2;     // M, >= 1
  int max_missed = 3;       // K, >= 1: consecutive frames without a hit before a drop
  ExtentRule extent = ExtentRule::kMean;
};

// The defaults above, with measurement_sigma taken from the camera's noise option.
TrackerConfig DefaultTrackerConfig(const DetectionNoise& camera_noise = {});

// The lowest frame rate (Hz) at which every particle up to max_particle_velocity (m/s) is
// seen in at least `frames` frames while it crosses a camera area of camera_length (m):
//   frames * max_particle_velocity / camera_length.
// Why: the fastest particle stays in the area for camera_length / max_particle_velocity;
// any time window of length frames / frame_rate contains `frames` frame instants whatever
// its phase against the frame clock. The default frames = 2 is the least a velocity can be
// estimated from (and the default confirm_hits).
double MinimumFrameRate(double camera_length, double max_particle_velocity, int frames = 2);

// Names the first field out of range ("sorting.tracking.<field>: ..."). The frame rate must
// reach MinimumFrameRate(camera_length, max_particle_velocity, max(2, confirm_hits)), so
// that the fastest particle is confirmed before it leaves; the message names that minimum.
// And x_activation must lie more than one frame's travel of the fastest particle past
// x_detect (max_particle_velocity / frame_rate), since a track is emitted up to one frame
// after it passes x_detect: otherwise predictions could come after the arrival.
EngineError ValidateTrackerConfig(const TrackerConfig& config);

}  // namespace sorter::engine::sorting
