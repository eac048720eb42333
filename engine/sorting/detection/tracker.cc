#include "engine/sorting/detection/tracker.h"

#include <Eigen/LU>
#include <cassert>
#include <cmath>
#include <limits>

#include "engine/sorting/detection/optimal_assignment.h"

namespace sorter::engine::sorting {

Tracker::Tracker(TrackerConfig config)
    : config_(config), last_frame_time_(-std::numeric_limits<double>::infinity()) {
  assert(ValidateTrackerConfig(config_).ok());
}

void Tracker::Frame(double t, const std::vector<Measurement>& in_area, std::vector<ArrivalPrediction>* out) {
  assert(t >= last_frame_time_);
  last_frame_time_ = t;
  PredictTracks(t);
  EndLeavingTracks(t, out);
  const std::vector<int> measurement_of_track = Associate(in_area);
  CountGateMisses(in_area, measurement_of_track);
  UpdateTracks(in_area, measurement_of_track);
  StartTracks(t, in_area, measurement_of_track);
}

void Tracker::Reconfigure(const TrackerConfig& config) {
  assert(ValidateTrackerConfig(config).ok());
  config_ = config;
}

std::vector<EndedTrack> Tracker::TakeEndedTracks() {
  std::vector<EndedTrack> out;
  out.swap(ended_);
  return out;
}

void Tracker::CountGateMisses(const std::vector<Measurement>& in_area, const std::vector<int>& measurement_of_track) {
  for (size_t i = 0; i < tracks_.size(); ++i) {
    if (!tracks_[i].confirmed || measurement_of_track[i] >= 0) continue;
    const uint32_t truth = tracks_[i].MajorityTruth();
    for (const Measurement& m : in_area) {
      if (m.truth_id == truth) {
        ++counters_.gate_misses;
        break;
      }
    }
  }
}

void Tracker::PredictTracks(double t) {
  for (Track& track : tracks_) {
    const double q_along = config_.process_noise_along > 0.0 ? config_.process_noise_along : config_.process_noise;
    track.filter.Predict(t - track.time, q_along, config_.process_noise);
    track.time = t;
  }
}

void Tracker::EndLeavingTracks(double t, std::vector<ArrivalPrediction>* out) {
  std::vector<Track> staying;
  staying.reserve(tracks_.size());
  for (Track& track : tracks_) {
    if (track.filter.position().x() <= config_.x_detect) {
      staying.push_back(std::move(track));
    } else if (track.confirmed && track.filter.velocity().x() > 0.0) {
      out->push_back(Predict(track, t));
      ++counters_.emitted;
      ended_.push_back({track.id(), track.TruthIds()});
    } else {
      ++counters_.left_unconfirmed;
      ended_.push_back({track.id(), track.TruthIds()});
    }
  }
  tracks_ = std::move(staying);
}

ArrivalPrediction Tracker::Predict(const Track& track, double t) const {
  const Eigen::Vector2d p = track.filter.position();
  const Eigen::Vector2d v = track.filter.velocity();
  const double flight = (config_.x_activation - p.x()) / v.x();
  ArrivalPrediction a;
  a.particle = track.MajorityTruth();
  a.track_id = track.id();
  a.reject = track.Reject();
  a.detect_time = t;
  a.arrival_time = t + flight;
  a.y_at_arrival = p.y() + v.y() * flight;
  a.y_extent = track.Extent(config_.extent);
  a.vx = v.x();
  a.vy = v.y();
  return a;
}

std::vector<int> Tracker::Associate(const std::vector<Measurement>& in_area) const {
  std::vector<int> measurement_of_track(tracks_.size(), -1);
  std::vector<char> taken(in_area.size(), 0);
  for (const bool confirmed : {true, false}) {
    std::vector<int> rows, cols;
    for (size_t i = 0; i < tracks_.size(); ++i) {
      if (tracks_[i].confirmed == confirmed) rows.push_back(static_cast<int>(i));
    }
    for (size_t j = 0; j < in_area.size(); ++j) {
      if (!taken[j]) cols.push_back(static_cast<int>(j));
    }
    if (rows.empty() || cols.empty()) continue;
    const Assignment a = SolveAssignment(AssociationCost(rows, cols, in_area));
    for (size_t r = 0; r < rows.size(); ++r) {
      if (a.row_to_col[r] < 0) continue;
      const int j = cols[a.row_to_col[r]];
      measurement_of_track[rows[r]] = j;
      taken[j] = 1;
    }
  }
  return measurement_of_track;
}

Eigen::MatrixXd Tracker::AssociationCost(const std::vector<int>& rows, const std::vector<int>& cols,
                                         const std::vector<Measurement>& in_area) const {
  Eigen::MatrixXd cost(rows.size(), cols.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    const CvKalmanFilter& f = tracks_[rows[r]].filter;
    const Eigen::Matrix2d s = f.InnovationCovariance(config_.measurement_sigma);
    const Eigen::Matrix2d s_inv = s.inverse();
    const double log_det = std::log(s.determinant());
    for (size_t c = 0; c < cols.size(); ++c) {
      const Measurement& m = in_area[cols[c]];
      const Eigen::Vector2d nu = Eigen::Vector2d(m.x, m.y) - f.position();
      const double d2 = nu.dot(s_inv * nu);
      cost(r, c) = d2 > config_.gate ? kForbidden : d2 + log_det;
    }
  }
  return cost;
}

void Tracker::UpdateTracks(const std::vector<Measurement>& in_area, const std::vector<int>& measurement_of_track) {
  std::vector<Track> kept;
  kept.reserve(tracks_.size());
  for (size_t i = 0; i < tracks_.size(); ++i) {
    Track& track = tracks_[i];
    const int j = measurement_of_track[i];
    if (j >= 0) {
      const Measurement& m = in_area[j];
      track.filter.Update(Eigen::Vector2d(m.x, m.y), config_.measurement_sigma);
      track.Record(m);
      track.misses = 0;
      if (!track.confirmed && track.hits() >= config_.confirm_hits) {
        track.confirmed = true;
        ++counters_.confirmed;
      }
    } else if (++track.misses >= config_.max_missed) {
      ++counters_.dropped;
      if (track.confirmed) ++counters_.dropped_confirmed;
      ended_.push_back({track.id(), track.TruthIds()});
      continue;
    }
    kept.push_back(std::move(track));
  }
  tracks_ = std::move(kept);
}

void Tracker::StartTracks(double t, const std::vector<Measurement>& in_area,
                          const std::vector<int>& measurement_of_track) {
  std::vector<char> used(in_area.size(), 0);
  for (int j : measurement_of_track) {
    if (j >= 0) used[j] = 1;
  }
  const bool prior = config_.start == TrackStart::kVelocityPrior;
  const Eigen::Vector2d velocity(prior ? config_.prior_vx : 0.0, 0.0);
  const double velocity_sigma = prior ? config_.prior_velocity_sigma : config_.max_particle_velocity;
  for (size_t j = 0; j < in_area.size(); ++j) {
    if (used[j]) continue;
    const Measurement& m = in_area[j];
    const CvKalmanFilter filter(Eigen::Vector2d(m.x, m.y), velocity, config_.measurement_sigma, velocity_sigma);
    tracks_.emplace_back(next_track_id_++, t, m, filter);
    ++counters_.started;
    if (config_.confirm_hits <= 1) {
      tracks_.back().confirmed = true;
      ++counters_.confirmed;
    }
  }
}

void Tracker::SaveState(StateWriter* w) const {
  w->Section("tracker");
  w->Vector(tracks_, [](StateWriter& o, const Track& t) { t.SaveState(&o); });
  const TrackerCounters& c = counters_;
  for (long long v :
       {c.started, c.confirmed, c.emitted, c.dropped, c.dropped_confirmed, c.left_unconfirmed, c.gate_misses}) {
    w->Pod<int64_t>(v);
  }
  w->Pod(next_track_id_);
  w->Pod(last_frame_time_);
}

EngineError Tracker::LoadState(StateReader* r) {
  std::vector<Track> tracks;
  int64_t v[7] = {};
  uint64_t next_id = 0;
  double last_frame = 0.0;
  if (!r->Section("tracker")) return r->error();
  size_t n = 0;
  if (!r->Size(&n, 20 * sizeof(double))) return r->error();
  tracks.reserve(n);
  for (size_t k = 0; k < n; ++k) {
    tracks.emplace_back(0, 0.0, Measurement{}, CvKalmanFilter(Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), 0, 0));
    if (!Track::LoadState(r, &tracks.back())) return r->error();
  }
  for (int64_t& x : v) {
    if (!r->Pod(&x)) return r->error();
  }
  if (!r->Pod(&next_id) || !r->Pod(&last_frame)) return r->error();
  tracks_ = std::move(tracks);
  counters_ = TrackerCounters{v[0], v[1], v[2], v[3], v[4], v[5], v[6]};
  next_track_id_ = next_id;
  last_frame_time_ = last_frame;
  return EngineError::Ok();
}

}  // namespace sorter::engine::sorting
