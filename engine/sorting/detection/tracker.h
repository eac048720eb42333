// The tracking sorting model (PHYSICS.md §5): multi-target tracking of particle centroids
// seen by an area-scan camera, one constant-velocity Kalman filter per track, and a
// constant-velocity arrival prediction at x_A when a track leaves the camera area.
//
//        camera area (frames at frame_rate)          belt edge     x_A
//   |<------------- camera_length ------------->|        |          |
//   x_detect - camera_length                 x_detect    0          x_activation
//
// Each Frame(t, measurements) runs these stages in order:
//   1. predict  every track's filter to t (white-acceleration process noise);
//   2. leave    a track whose predicted x has passed x_detect ends: a confirmed one emits
//               its ArrivalPrediction, from its filtered state carried forward with constant
//               velocity (the seed's prediction), with detect_time = t. That is up to one
//               frame after the particle passed x_detect, hence the validated lead
//               x_activation - x_detect > max_particle_velocity / frame_rate;
//   3. associate global nearest neighbour: the cost of track i and measurement j is the
//               innovation's negative log-likelihood d2 + ln det S (d2 the squared
//               Mahalanobis distance, S its covariance), pairs with d2 > gate are forbidden,
//               and SolveAssignment picks the most pairs at the least total cost. Our
//               choices: the ln det S term makes a wide, uncertain track pay for a
//               measurement that a tight one also explains; and the assignment runs as a
//               cascade, confirmed tracks first, then tentative tracks on the measurements
//               left, so that the tentative track born of one gate miss (1 % of frames at
//               the 99 % gate) cannot take its particle from the confirmed track that
//               lost it for a frame;
//   4. update   matched tracks (filter update, votes; confirmed at confirm_hits hits);
//               unmatched tracks count a miss and are dropped after max_missed in a row;
//   5. start    a tentative track at every measurement left unmatched.
// A track that leaves before it is confirmed ends without a prediction (counted in
// left_unconfirmed; it and dropped_confirmed are our additions to the four counters).
// Tracks are kept in the order they started and measurements in the order given, so
// results are deterministic.
//
// The caller passes the measurements of the particles whose centroid lies in the camera
// area at t (what the camera sees), with the camera's noise already applied.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/sorting/detection/detection_types.h"
#include "engine/sorting/detection/track.h"
#include "engine/sorting/detection/tracker_config.h"

namespace sorter::engine::sorting {

struct TrackerCounters {
  long long started = 0;           // tentative tracks begun
  long long confirmed = 0;         // tracks that reached confirm_hits hits
  long long emitted = 0;           // confirmed tracks that left the area with a prediction
  long long dropped = 0;           // tracks ended after max_missed frames without a hit;
                                   // mostly tentative tracks born of a gate miss
  long long dropped_confirmed = 0; // the confirmed among them: particles lost from view
  long long left_unconfirmed = 0;  // tracks that left the area unconfirmed (or, confirmed,
                                   // with v_x <= 0): no prediction
  long long gate_misses = 0;       // frames in which a confirmed track got no measurement
                                   // although one of its particle (its majority truth id,
                                   // evaluation only) was in the frame
};

// A track that ended (emitted, dropped or left unconfirmed), for evaluation: which
// particles its measurements came from (shadow_predictions.h counts fragments and mixes).
struct EndedTrack {
  uint64_t track_id = 0;
  std::vector<uint32_t> truth_ids;  // first-seen order; more than one = association error
};

class Tracker {
 public:
  // REQUIRES: ValidateTrackerConfig(config).ok().
  explicit Tracker(TrackerConfig config);

  // One camera frame at time t (s, not earlier than the previous frame). Appends the
  // predictions of the tracks that left the area to *out.
  void Frame(double t, const std::vector<Measurement>& in_area, std::vector<ArrivalPrediction>* out);

  const TrackerConfig& config() const { return config_; }
  // A new config for the tracks alive now (the run's arrangement moved x_A and the prior
  // at the end of its warm-up): particles in the camera area keep their tracks instead of
  // starting new ones too close to x_detect to be confirmed.
  // REQUIRES: ValidateTrackerConfig(config).ok().
  void Reconfigure(const TrackerConfig& config);
  const TrackerCounters& counters() const { return counters_; }
  // Tracks alive now (tentative and confirmed), in the order they started.
  const std::vector<Track>& tracks() const { return tracks_; }
  // The tracks that ended since the last call (evaluation only; not part of the state:
  // the caller drains it after every Frame).
  std::vector<EndedTrack> TakeEndedTracks();

  // Checkpoints (docs/checkpoints.md): the tracks, counters and frame clock; the config is
  // the constructor's. LoadState into a tracker built from the same config.
  void SaveState(StateWriter* out) const;
  EngineError LoadState(StateReader* in);

 private:
  void PredictTracks(double t);
  void EndLeavingTracks(double t, std::vector<ArrivalPrediction>* out);
  std::vector<int> Associate(const std::vector<Measurement>& in_area) const;  // by track
  Eigen::MatrixXd AssociationCost(const std::vector<int>& rows, const std::vector<int>& cols,
                                  const std::vector<Measurement>& in_area) const;
  void CountGateMisses(const std::vector<Measurement>& in_area, const std::vector<int>& measurement_of_track);
  void UpdateTracks(const std::vector<Measurement>& in_area, const std::vector<int>& measurement_of_track);
  void StartTracks(double t, const std::vector<Measurement>& in_area, const std::vector<int>& measurement_of_track);
  ArrivalPrediction Predict(const Track& track, double t) const;

  TrackerConfig config_;
  std::vector<Track> tracks_;
  TrackerCounters counters_;
  std::vector<EndedTrack> ended_;
  uint64_t next_track_id_ = 1;
  double last_frame_time_;
};

}  // namespace sorter::engine::sorting
