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

std::vector<uint32_t> Track::TruthIds() const {
  std::vector<uint32_t> ids;
  ids.reserve(votes_.size());
  for (const TruthVote& v : votes_) ids.push_back(v.truth_id);
  return ids;
}

double Track::Extent(ExtentRule rule) const {
  return rule == ExtentRule::kMax ? extent_max_ : extent_sum_ / static_cast<double>(hits_);
}

void Track::SaveState(StateWriter* w) const {
  filter.SaveState(w);
  w->Pod(time);
  w->Pod<int32_t>(misses);
  w->Bool(confirmed);
  w->Pod(id_);
  w->Pod<int32_t>(hits_);
  w->Pod<int32_t>(reject_votes_);
  w->Pod(extent_sum_);
  w->Pod(extent_max_);
  w->Vector(votes_, [](StateWriter& o, const TruthVote& v) {
    o.Pod(v.truth_id);
    o.Pod<int32_t>(v.count);
    o.Pod<int32_t>(v.last_hit);
  });
}

bool Track::LoadState(StateReader* r, Track* out) {
  Track t;
  int32_t misses = 0, hits = 0, reject_votes = 0;
  if (!t.filter.LoadState(r) || !r->Pod(&t.time) || !r->Pod(&misses) || !r->Bool(&t.confirmed) || !r->Pod(&t.id_) ||
      !r->Pod(&hits) || !r->Pod(&reject_votes) || !r->Pod(&t.extent_sum_) || !r->Pod(&t.extent_max_) ||
      !r->Vector(
          &t.votes_,
          [](StateReader& in, TruthVote* v) {
            int32_t count = 0, last_hit = 0;
            if (!in.Pod(&v->truth_id) || !in.Pod(&count) || !in.Pod(&last_hit)) return false;
            v->count = count;
            v->last_hit = last_hit;
            return true;
          },
          3 * sizeof(int32_t))) {
    return false;
  }
  t.misses = misses;
  t.hits_ = hits;
  t.reject_votes_ = reject_votes;
  // Majority() reads votes_.front(): a track always has its first measurement's vote.
  if (t.votes_.empty() || hits < 1) return r->Fail("a track without measurements");
  *out = std::move(t);
  return true;
}

}  // namespace sorter::engine::sorting
