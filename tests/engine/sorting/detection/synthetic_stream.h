// Synthetic particle streams for the tracker tests: point particles on piecewise-straight
// paths whose velocity may change by a small random step at every camera frame while they
// are on the belt (x < 0), and stays constant in free flight. The exact crossing of any x
// (time, y, velocity) is known, so every sorting model's prediction can be scored against
// the truth.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/sorting/detection/detection_noise.h"
#include "engine/sorting/detection/detection_types.h"
#include "engine/sorting/detection/tracker.h"

namespace sorter::engine::sorting::synthetic {

struct SyntheticParticle {
  uint32_t id = 0;
  int first_frame = 0;                     // frame index of position[0]
  std::vector<Eigen::Vector2d> position;   // m, at frames first_frame, first_frame + 1, ...
  std::vector<Eigen::Vector2d> velocity;   // m/s, from position[n] to position[n + 1]
  double y_extent = 0.01;                  // m
  bool reject = true;
};

struct Crossing {
  double time = 0.0;          // s
  double y = 0.0;             // m
  Eigen::Vector2d velocity;   // m/s, during the crossing
};

// The first crossing of x (the path must reach it).
Crossing CrossingOf(const SyntheticParticle& p, double x, double frame_period);

// Builds a particle starting at frame first_frame at (x0, y0) with velocity v0, stepped
// per frame until it passes x_end; on the belt each frame adds N(0, step_sigma) to each
// velocity component (drawn from *rng).
SyntheticParticle MakeParticle(uint32_t id, int first_frame, const Eigen::Vector2d& start, const Eigen::Vector2d& v0,
                               double step_sigma, double frame_period, double x_end, std::mt19937_64* rng);

struct StreamSpec {
  int particles = 300;
  double vx_mean = 1.2, vx_sigma = 0.15;  // m/s
  double vy_sigma = 0.05;                 // m/s
  double step_sigma = 0.0;                // m/s per frame, on the belt
  double spawn_probability = 0.5;         // per frame: at most one new particle a frame
  double min_spawn_gap_y = 0.008;         // m, from particles started in the last 10 frames
  uint64_t seed = 7;
};

// Particles start just upstream of the camera area, y uniform in [0.01, 0.13] m.
std::vector<SyntheticParticle> MakeStream(const StreamSpec& spec, const TrackerConfig& tracker, double x_end);

// Feeds the tracker every frame in which some particle is in the camera area (true
// centroid in [x_detect - camera_length, x_detect]), with camera noise applied, until
// every particle has left; returns the tracker's predictions.
std::vector<ArrivalPrediction> RunTracker(const std::vector<SyntheticParticle>& stream, const DetectionNoise& noise,
                                          Tracker* tracker);

// Root-mean-square errors of predictions against the particles' true arrival at x_A.
struct ArrivalErrors {
  double rms_time = 0.0;  // s
  double rms_y = 0.0;     // m
  int scored = 0;         // particles with a prediction
  int duplicates = 0;     // further predictions for a particle already scored
};
ArrivalErrors ScoreArrivals(const std::vector<SyntheticParticle>& stream, const std::vector<ArrivalPrediction>& predictions,
                            double x_activation, double frame_period);

}  // namespace sorter::engine::sorting::synthetic
