#include "engine/sorting/run/shadow_predictions.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace sorter::engine::sorting {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct AbsStats {
  double mean = kNaN, rms = kNaN, p95 = kNaN;
};

AbsStats Stats(std::vector<double> v) {
  AbsStats s;
  if (v.empty()) return s;
  double sum = 0.0, sum2 = 0.0;
  for (double& x : v) {
    x = std::abs(x);
    sum += x;
    sum2 += x * x;
  }
  const double n = static_cast<double>(v.size());
  s.mean = sum / n;
  s.rms = std::sqrt(sum2 / n);
  std::sort(v.begin(), v.end());
  const double rank = 0.95 * (n - 1.0);
  const size_t lo = static_cast<size_t>(std::floor(rank));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  s.p95 = v[lo] + (rank - static_cast<double>(lo)) * (v[hi] - v[lo]);
  return s;
}

}  // namespace

PredictionSummaryRow SummarisePredictions(SortingModelKind model, const std::vector<PredictionRow>& rows,
                                          double half_pitch) {
  PredictionSummaryRow s;
  s.model = SortingModelName(model);
  std::vector<double> dt, dy;
  std::set<uint32_t> particles;
  long long over = 0;
  for (const PredictionRow& r : rows) {
    if (r.model != s.model) continue;
    ++s.predictions;
    particles.insert(r.particle);
    if (!std::isfinite(r.time_error) || !std::isfinite(r.y_error)) continue;
    dt.push_back(r.time_error * 1e3);
    dy.push_back(r.y_error * 1e3);
    if (std::abs(r.y_error) > half_pitch) ++over;
  }
  s.with_truth = static_cast<long long>(dt.size());
  s.particles = static_cast<long long>(particles.size());
  const AbsStats t = Stats(dt), y = Stats(dy);
  s.mean_abs_time_error_ms = t.mean;
  s.rms_time_error_ms = t.rms;
  s.p95_abs_time_error_ms = t.p95;
  s.mean_abs_y_error_mm = y.mean;
  s.rms_y_error_mm = y.rms;
  s.p95_abs_y_error_mm = y.p95;
  s.y_error_over_half_pitch_share = dt.empty() ? kNaN : static_cast<double>(over) / static_cast<double>(dt.size());
  return s;
}

void ShadowPredictions::Record(SortingModelKind model, bool fired, const ArrivalPrediction& p,
                               const std::string& material) {
  PredictionRow r;
  r.particle = p.particle;
  r.material = material;
  r.model = SortingModelName(model);
  r.fired = fired;
  r.track_id = p.track_id;
  r.detect_time = p.detect_time;
  r.predicted_time = p.arrival_time;
  r.predicted_y = p.y_at_arrival;
  r.true_time = r.true_y = r.time_error = r.y_error = kNaN;
  rows_.push_back(std::move(r));
}

void ShadowPredictions::NoteArrival(uint32_t particle, double t, double y) { arrivals_.emplace(particle, Arrival{t, y}); }

void ShadowPredictions::NoteCameraParticle(uint32_t particle) { tracks_of_particle_.emplace(particle, 0); }

void ShadowPredictions::NoteEndedTracks(const std::vector<EndedTrack>& tracks) {
  for (const EndedTrack& t : tracks) {
    if (t.truth_ids.size() > 1) ++association_errors_;
    for (uint32_t id : t.truth_ids) ++tracks_of_particle_[id];
  }
}

void ShadowPredictions::Finish(double half_pitch, long long gate_misses, long long tracks_started,
                               std::vector<PredictionRow>* rows, std::vector<PredictionSummaryRow>* summary) const {
  *rows = rows_;
  std::set<uint32_t> tracked;
  for (PredictionRow& r : *rows) {
    if (r.model == SortingModelName(SortingModelKind::kTracking)) tracked.insert(r.particle);
    const auto a = arrivals_.find(r.particle);
    if (a == arrivals_.end()) continue;
    r.true_time = a->second.time;
    r.true_y = a->second.y;
    r.time_error = r.predicted_time - r.true_time;
    r.y_error = r.predicted_y - r.true_y;
  }
  summary->clear();
  for (SortingModelKind m :
       {SortingModelKind::kLineScan, SortingModelKind::kTracking, SortingModelKind::kIdealConstantVelocity}) {
    summary->push_back(SummarisePredictions(m, *rows, half_pitch));
  }
  PredictionSummaryRow& t = (*summary)[1];
  t.camera_particles = static_cast<long long>(tracks_of_particle_.size());
  t.tracks_started = tracks_started;
  t.gate_misses = gate_misses;
  t.association_errors = association_errors_;
  long long sum = 0;
  for (const auto& [id, n] : tracks_of_particle_) {
    sum += n;
    t.tracks_per_particle_max = std::max<long long>(t.tracks_per_particle_max, n);
    if (n > 1) ++t.fragmented_particles;
    // Only those that reached x_A: a particle still on the belt at the end may yet be.
    if (tracked.count(id) == 0 && arrivals_.count(id) > 0) ++t.never_tracked;
  }
  t.tracks_per_particle_mean =
      t.camera_particles > 0 ? static_cast<double>(sum) / static_cast<double>(t.camera_particles) : kNaN;
}

void ShadowPredictions::SaveState(StateWriter* w) const {
  w->Section("shadow_predictions");
  w->Vector(rows_, [](StateWriter& o, const PredictionRow& r) {
    o.Pod(r.particle);
    o.String(r.material);
    o.String(r.model);
    o.Bool(r.fired);
    o.Pod(r.track_id);
    o.Pod(r.detect_time);
    o.Pod(r.predicted_time);
    o.Pod(r.predicted_y);
  });
  w->Size(arrivals_.size());
  for (const auto& [id, a] : arrivals_) {
    w->Pod(id);
    w->Pod(a.time);
    w->Pod(a.y);
  }
  w->Size(tracks_of_particle_.size());
  for (const auto& [id, n] : tracks_of_particle_) {
    w->Pod(id);
    w->Pod<int32_t>(n);
  }
  w->Pod<int64_t>(association_errors_);
}

bool ShadowPredictions::LoadState(StateReader* r) {
  if (!r->Section("shadow_predictions")) return false;
  if (!r->Vector(
          &rows_,
          [](StateReader& in, PredictionRow* row) {
            if (!in.Pod(&row->particle) || !in.String(&row->material) || !in.String(&row->model) ||
                !in.Bool(&row->fired) || !in.Pod(&row->track_id) || !in.Pod(&row->detect_time) ||
                !in.Pod(&row->predicted_time) || !in.Pod(&row->predicted_y)) {
              return false;
            }
            row->true_time = row->true_y = row->time_error = row->y_error = kNaN;
            return true;
          },
          8)) {
    return false;
  }
  size_t n = 0;
  arrivals_.clear();
  if (!r->Size(&n, 20)) return false;
  for (size_t k = 0; k < n; ++k) {
    uint32_t id = 0;
    Arrival a{0.0, 0.0};
    if (!r->Pod(&id) || !r->Pod(&a.time) || !r->Pod(&a.y)) return false;
    arrivals_.emplace(id, a);
  }
  tracks_of_particle_.clear();
  if (!r->Size(&n, 8)) return false;
  for (size_t k = 0; k < n; ++k) {
    uint32_t id = 0;
    int32_t count = 0;
    if (!r->Pod(&id) || !r->Pod(&count)) return false;
    tracks_of_particle_.emplace(id, count);
  }
  int64_t errors = 0;
  if (!r->Pod(&errors)) return false;
  association_errors_ = errors;
  return true;
}

}  // namespace sorter::engine::sorting
