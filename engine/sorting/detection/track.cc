#include "engine/sorting/detection/track.h"

#include <algorithm>

namespace sorter::engine::sorting {

Track::Track(uint64_t id, double t, const Measurement& first, const CvKalmanFilter& f)
    : filter(f), time(t), id_(id) {
  Record(first);
}

void Track::Record(const Measurement& m) {
  const int index = hits_++;
  if (m.reject) ++reject_votes_;
  extent_sum_ += m.y_extent;
  extent_max_ = std::max(extent_max_, m.y_extent);
  for (TruthVote& v : votes_) {
    if (v.truth_id == m.truth_id) {
      ++v.count;
      v.last_hit = index;
      return;
    }
  }
  votes_.push_back({m.truth_id, 1, index});
}

const Track::TruthVote& Track::Majority() const {
  const TruthVote* best = &votes_.front();
  for (const TruthVote& v : votes_) {
    if (v.count > best->count || (v.count == best->count && v.last_hit > best->last_hit)) best = &v;
  }
  return *best;
}

uint32_t Track::MajorityTruth() const { return Majority().truth_id; }

int Track::MajorityTruthHits() const { return Majority().count; }

double Track::Extent(ExtentRule rule) const {
  return rule == ExtentRule::kMax ? extent_max_ : extent_sum_ / static_cast<double>(hits_);
}

}  // namespace sorter::engine::sorting
