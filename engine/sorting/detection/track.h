// One track of the Tracker: its Kalman filter and what its measurements said.
//
// Votes, our choices:
// - class: reject when at least half of the measurements said reject (a tie is decided
//   toward ejection: the sorter exists to remove reject material);
// - truth id (for evaluation only, never for association): the id held by most of the
//   track's measurements; a tie goes to the id seen most recently. A track that followed one
//   particle throughout reports that particle; one that swapped reports the particle it
//   followed longest.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/sorting/detection/cv_kalman_filter.h"
#include "engine/sorting/detection/detection_types.h"
#include "engine/sorting/detection/tracker_config.h"

namespace sorter::engine::sorting {

class Track {
 public:
  // Starts a track from its first measurement at time t (s).
  Track(uint64_t id, double t, const Measurement& first, const CvKalmanFilter& filter);

  // Records a measurement associated with the track (the filter is updated separately).
  void Record(const Measurement& m);

  uint64_t id() const { return id_; }
  int hits() const { return hits_; }
  bool Reject() const { return 2 * reject_votes_ >= hits_; }
  uint32_t MajorityTruth() const;
  // How many measurements carried MajorityTruth(): hits() for a track that never swapped.
  int MajorityTruthHits() const;
  // Every truth id among the track's measurements, in first-seen order (evaluation only:
  // more than one means the association mixed particles).
  std::vector<uint32_t> TruthIds() const;
  double Extent(ExtentRule rule) const;

  // Checkpoints: the filter, the votes and the counts. LoadState returns a track only
  // when the bytes hold a valid one.
  void SaveState(StateWriter* out) const;
  static bool LoadState(StateReader* in, Track* out);

  CvKalmanFilter filter{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), 0.0, 0.0};
  double time = 0.0;   // s, the time of the filter's state
  int misses = 0;      // consecutive frames without a hit
  bool confirmed = false;

 private:
  Track() = default;  // for LoadState
  struct TruthVote {
    uint32_t truth_id;
    int count;
    int last_hit;  // index of the latest measurement with this id
  };
  const TruthVote& Majority() const;

  uint64_t id_ = 0;
  int hits_ = 0;
  int reject_votes_ = 0;
  double extent_sum_ = 0.0;
  double extent_max_ = 0.0;
  std::vector<TruthVote> votes_;  // in first-seen order
};

}  // namespace sorter::engine::sorting
