#include "engine/sorting/run/sorting_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <tuple>
#include <utility>

#include "engine/dem/transport/feed_inlet.h"
#include "engine/dem/world/dem_world.h"
#include "engine/fluid/analytic_twin_jet_field.h"
#include "engine/fluid/nozzle_bar.h"
#include "engine/sorting/run/feed_occupancy.h"
#include "engine/sorting/run/flight_recheck.h"
#include "engine/sorting/detection/detection_noise.h"
#include "engine/sorting/detection/icv_predictor.h"
#include "engine/sorting/detection/line_scan_predictor.h"
#include "engine/sorting/detection/nozzle_choice.h"
#include "engine/sorting/detection/tracker.h"
#include "engine/sorting/rates/fate_counter.h"
#include "engine/sorting/rates/sorting_rates.h"
#include "engine/sorting/run/container_capture.h"
#include "engine/sorting/run/jet_drag_forcing.h"
#include "engine/sorting/run/sorting_setup.h"
#include "engine/sorting/run/sorting_shapes.h"
#include "engine/sorting/valves/valve_bank.h"
#include "engine/core/format.h"

namespace sorter::engine::sorting {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Fates each present class needs before an interval-width stop is trusted.
constexpr long long kMinFatesForTarget = 10;

// What the run knows of each particle, by id (ids are handed out in sequence).
struct ParticleInfo {
  int shape = -1;
  bool reject = false;
  bool classified_reject = false;
  bool detected = false;
  bool predicted = false;       // a prediction was made (line crossing or track end)
  int commands = 0;
  bool has_fate = false;
  double edge_velocity = kNaN;
  Fate fate = Fate::kInFlight;
  bool cleared_edge = false;    // noted as a candidate for the error budget's recheck
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
};

class SortingRunner {
 public:
  SortingRunner(const SortingRunConfig& c, const SortingShapes& shapes, const dem::DemModel& model)
      : c_(c),
        shapes_(shapes),
        model_(model),
        world_(model, c.threads),
        drag_(shapes, fluid::AirProperties{c.air_density, c.air_viscosity}, c.drag_area),
        rng_(c.seed ^ 0x50a7'1e55'eedULL) {
    if (c.mass_flow > 0.0) {
      inlet_ = std::make_unique<dem::FeedInlet>(model, dem::FeedInletConfig{c.feed_box, c.mass_flow, shapes.components,
                                                                            c.seed, 20});
      world_.AddSource(inlet_.get());
    }
    for (const dem::ClumpShape& shape : shapes.shapes) {
      double r = 0.0;
      for (size_t k = 0; k < shape.radii.size(); ++k) r = std::max(r, shape.offsets[k].norm() + shape.radii[k]);
      bounding_radius_.push_back(r);
    }
  }

  EngineError Run(RunObserver& observer, dem::SnapshotSink* snapshots, double snapshot_interval,
                  SortingRunResult* out);

 private:
  EngineError PlaceParticles();
  EngineError Arrange(const SortingArrangement& a);
  void EnsureJets(double t);
  void BuildJets();
  EngineError Optimise(SortingRunResult* out);
  void NoteNewParticles();
  void Sense(double t_prev, double t);
  void Actuate(const ArrivalPrediction& p, double now);
  void DecideFates(double t);
  void RecordFate(uint32_t id, Fate fate, double t);
  void SampleRates(double t, SortingRunResult* out);
  EngineError Snapshot(dem::SnapshotSink* sink);
  Measurement Measure(size_t c, uint32_t id);
  std::string ProgressDetail(double t) const;
  void Finish(double wall_seconds, SortingRunResult* out);
  EngineError Recheck(SortingRunResult* out);

  const SortingRunConfig& c_;
  const SortingShapes& shapes_;
  const dem::DemModel& model_;
  dem::DemWorld world_;
  JetDragForcing drag_;
  std::unique_ptr<dem::FeedInlet> inlet_;
  std::mt19937_64 rng_;

  SortingArrangement arrangement_;
  bool optimised_ = false;
  AdjustmentRow adjustment_row_;
  // The jets (field, bar, drag forcing) exist only once a valve is commanded (or the bar
  // is permanently open): a run that never fires spends no time and memory on air.
  fluid::NozzleBarConfig bar_config_;
  std::unique_ptr<fluid::NozzleBar> bar_;
  double jets_built_at_ = kNaN;
  std::unique_ptr<ContainerCapture> capture_;
  ValveBank valves_;
  NozzleBarLayout layout_;
  std::optional<LineScanPredictor> line_scan_;
  std::optional<IcvPredictor> icv_;
  std::unique_ptr<Tracker> tracker_;
  DetectionNoise noise_;
  double line_scan_velocity_ = 0.0;
  double measured_velocity_ = 0.0;

  std::vector<ParticleInfo> info_;
  std::vector<double> bounding_radius_;    // m, by shape
  std::vector<FlightStart> flight_starts_;  // every particle that cleared the edge while counting
  size_t removed_seen_ = 0;
  FateCounter fates_;
  std::vector<ParticleFateRow> fate_rows_;
  std::vector<uint32_t> captured_;
  // Edge crossings during the warm-up's second half, for the measured particle velocity.
  std::vector<double> warmup_velocity_sum_, warmup_velocity_count_;
  long long commands_before_warmup_ = 0;
  bool counting_ = false;
};

EngineError SortingRunner::PlaceParticles() {
  for (size_t k = 0; k < c_.particles.size(); ++k) {
    const SortingParticle& p = c_.particles[k];
    const int shape = shapes_.shapes_of_material[p.material][p.template_index];
    if (EngineError e = world_.AddClump(shape, p.position, p.velocity, Eigen::Quaterniond::Identity(),
                                        Eigen::Vector3d::Zero());
        !e.ok()) {
      e.message = Format("sorting.particles[%zu]: ", k) + e.message;
      return e;
    }
  }
  NoteNewParticles();
  return EngineError::Ok();
}

EngineError SortingRunner::Arrange(const SortingArrangement& a) {
  arrangement_ = a;
  fluid::NozzleBarConfig bar;
  bar.nozzle_count = c_.nozzle_count;
  bar.pitch = c_.nozzle_pitch;
  bar.y_centre = 0.5 * c_.geometry.belt_width;
  bar.outlet_x = a.nozzle.x;
  bar.outlet_z = a.nozzle.z;
  bar.jet_angle_deg = a.nozzle.jet_angle_deg;
  if (EngineError e = fluid::ValidateNozzleBarConfig(bar); !e.ok()) return e;
  bar_config_ = bar;
  if (bar_) BuildJets();  // the arrangement moved the bar after the jets were needed
  const double half_bar = 0.5 * c_.nozzle_count * c_.nozzle_pitch;
  capture_ = std::make_unique<ContainerCapture>(
      ContainerCaptureConfig{a.reject, a.accept, a.accept_x, bar.y_centre - half_bar, bar.y_centre + half_bar});
  layout_ = NozzleBarLayout{c_.nozzle_count, c_.nozzle_pitch, bar.y_centre - half_bar};
  const double v_line = line_scan_velocity_ > 0.0 ? line_scan_velocity_ : c_.geometry.belt_velocity;
  line_scan_.reset();
  icv_.reset();
  tracker_.reset();
  switch (c_.model) {
    case SortingModelKind::kLineScan:
      line_scan_ = LineScanPredictor{c_.detection.detect_x, a.activation_x, v_line};
      if (EngineError e = ValidateLineScanPredictor(*line_scan_); !e.ok()) return e;
      break;
    case SortingModelKind::kIdealConstantVelocity:
      icv_ = IcvPredictor{c_.detection.detect_x, a.activation_x};
      if (EngineError e = ValidateIcvPredictor(*icv_); !e.ok()) return e;
      break;
    case SortingModelKind::kTracking: {
      TrackerConfig t = TrackerConfigFor(c_, a.activation_x, v_line);
      if (EngineError e = ValidateTrackerConfig(t); !e.ok()) return e;
      tracker_ = std::make_unique<Tracker>(t);
      break;
    }
  }
  return EngineError::Ok();
}

void SortingRunner::BuildJets() {
  std::shared_ptr<const fluid::SingleNozzleField> field = c_.field;
  if (!field) field = std::make_shared<fluid::AnalyticTwinJetField>(c_.jet);
  bar_ = std::make_unique<fluid::NozzleBar>(bar_config_, std::move(field));
  drag_.SetBar(bar_.get());
}

void SortingRunner::EnsureJets(double t) {
  if (bar_) return;
  BuildJets();
  world_.AddForcing(&drag_);
  jets_built_at_ = t;
}

// Clumps get ids in insertion order and the world keeps its arrays in that order (new
// ones are appended, removal keeps the order), so the unseen ones are a tail of the state:
// found from the end, without a pass over every clump each step.
void SortingRunner::NoteNewParticles() {
  const dem::DemState& s = world_.state();
  size_t first = s.size();
  while (first > 0 && s.id[first - 1] >= info_.size()) --first;
  if (first == s.size()) return;
  info_.resize(s.id.back() + 1);
  for (size_t c = first; c < s.size(); ++c) {
    ParticleInfo& p = info_[s.id[c]];
    p.shape = s.shape[c];
    p.reject = c_.materials[shapes_.material_of_shape[p.shape]].reject;
    // A classification error belongs to the particle (its surface fools the sensor), so
    // it is drawn once, not per camera frame.
    const bool flip = c_.detection.misclassification > 0.0 && UnitUniform(&rng_) < c_.detection.misclassification;
    p.classified_reject = flip ? !p.reject : p.reject;
    p.previous = s.position[c];
  }
}

Measurement SortingRunner::Measure(size_t c, uint32_t id) {
  const dem::DemState& s = world_.state();
  const dem::ClumpShape& shape = shapes_.shapes[s.shape[c]];
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (size_t k = 0; k < shape.radii.size(); ++k) {
    const double y = s.position[c].y() + (s.orientation[c] * shape.offsets[k]).y();
    lo = std::min(lo, y - shape.radii[k]);
    hi = std::max(hi, y + shape.radii[k]);
  }
  Measurement m{id, s.position[c].x(), s.position[c].y(), hi - lo, info_[id].classified_reject};
  if (noise_.position_sigma > 0.0) ApplyNoise(noise_, &m, &rng_);
  return m;
}

// Line scan and ICV see a particle once, when its centroid crosses the detection line
// during a step (time interpolated linearly inside the step); the camera of the tracking
// model takes frames of the whole area.
void SortingRunner::Sense(double t_prev, double t) {
  const dem::DemState& s = world_.state();
  const double xd = c_.detection.detect_x;
  if (tracker_) {
    const double period = 1.0 / c_.detection.frame_rate;
    // A frame at every multiple of the period that falls inside this step.
    const long long frame = static_cast<long long>(std::floor(t / period));
    if (static_cast<double>(frame) * period <= t_prev) return;
    std::vector<Measurement> seen;
    const double x_lo = xd - c_.detection.camera_length;
    for (size_t c = 0; c < s.size(); ++c) {
      const Eigen::Vector3d& p = s.position[c];
      if (p.x() < x_lo || p.x() > xd || p.z() > 0.05) continue;
      seen.push_back(Measure(c, s.id[c]));
      info_[s.id[c]].detected = true;
    }
    std::vector<ArrivalPrediction> predictions;
    tracker_->Frame(t, seen, &predictions);
    for (const ArrivalPrediction& p : predictions) Actuate(p, t);
    return;
  }
  for (size_t c = 0; c < s.size(); ++c) {
    const uint32_t id = s.id[c];
    ParticleInfo& info = info_[id];
    const double x0 = info.previous.x(), x1 = s.position[c].x();
    if (info.predicted || !(x0 < xd && x1 >= xd)) continue;
    const double f = (xd - x0) / (x1 - x0);
    const double t_cross = t_prev + f * (t - t_prev);
    info.detected = info.predicted = true;
    const Measurement m = Measure(c, id);
    if (line_scan_) {
      Actuate(line_scan_->Predict(t_cross, m), t);
    } else if (icv_) {
      if (auto p = icv_->Predict(t_cross, m, s.velocity[c].x(), s.velocity[c].y())) Actuate(*p, t);
    }
  }
}

void SortingRunner::Actuate(const ArrivalPrediction& p, double now) {
  if (p.particle < info_.size()) info_[p.particle].predicted = true;
  if (!p.reject) return;
  const std::vector<int> nozzles = ChooseNozzles(layout_, p.y_at_arrival, p.y_extent, c_.detection.max_nozzles);
  const double start = std::max(p.arrival_time, now);
  if (!nozzles.empty()) EnsureJets(now);
  for (int n : nozzles) {
    // Validated inputs make Command's refusals impossible; a refusal would be a bug here,
    // so it is not silently dropped but shows as a missing log row in the tests.
    if (valves_.Command(n, p.particle, start, start + arrangement_.activation_duration, now).ok() &&
        p.particle < info_.size()) {
      ++info_[p.particle].commands;
    }
  }
}

void SortingRunner::RecordFate(uint32_t id, Fate fate, double t) {
  ParticleInfo& info = info_[id];
  if (info.has_fate) return;
  info.has_fate = true;
  info.fate = fate;
  if (!counting_) return;
  const int material = shapes_.material_of_shape[info.shape];
  const double mass = shapes_.mass_of_shape[info.shape];
  // Ids are unique and each gets one fate (has_fate above), so Record cannot refuse.
  (void)fates_.Record(id, info.reject ? ParticleClass::kReject : ParticleClass::kAccept, fate, mass, t);
  ParticleFateRow row;
  row.particle = id;
  row.material = c_.materials[material].name;
  row.reject = info.reject;
  row.detected = info.detected;
  row.classified_reject = info.classified_reject;
  row.commands = info.commands;
  row.fate = FateName(fate);
  row.time = t;
  row.mass = mass;
  row.edge_velocity = info.edge_velocity;
  fate_rows_.push_back(std::move(row));
}

void SortingRunner::DecideFates(double t) {
  const dem::DemState& s = world_.state();
  captured_.clear();
  for (size_t c = 0; c < s.size(); ++c) {
    const uint32_t id = s.id[c];
    ParticleInfo& info = info_[id];
    const Eigen::Vector3d& p = s.position[c];
    if (info.previous.x() < 0.0 && p.x() >= 0.0) {
      info.edge_velocity = s.velocity[c].x();
      if (!counting_ && t >= 0.5 * c_.warmup) {
        const int m = shapes_.material_of_shape[info.shape];
        warmup_velocity_sum_[m] += s.velocity[c].x();
        warmup_velocity_count_[m] += 1.0;
      }
    }
    if (counting_ && c_.recheck_sample > 0 && !info.cleared_edge && p.x() > bounding_radius_[info.shape]) {
      info.cleared_edge = true;
      flight_starts_.push_back({id, info.shape, t, p, s.velocity[c], s.orientation[c], s.body_rate[c]});
    }
    if (p.x() > 0.0 || info.previous.x() > 0.0) {
      if (Fate fate; FateOfCapture(capture_->Classify(info.previous, p), &fate)) {
        RecordFate(id, fate, t);
        captured_.push_back(id);
      }
    }
    info.previous = p;
  }
  const auto& removed = world_.removed();
  for (; removed_seen_ < removed.size(); ++removed_seen_) RecordFate(removed[removed_seen_].id, Fate::kLost, t);
  if (!captured_.empty()) world_.RemoveClumps(captured_);
}

EngineError SortingRunner::Optimise(SortingRunResult* out) {
  // The measured mean edge velocity per material during the warm-up's second half; a
  // material that did not cross takes the mean of all, and with no crossings at all the
  // belt velocity stands in (explicit single particles).
  double sum = 0.0, count = 0.0;
  for (size_t m = 0; m < c_.materials.size(); ++m) {
    sum += warmup_velocity_sum_[m];
    count += warmup_velocity_count_[m];
  }
  measured_velocity_ = count > 0.0 ? sum / count : c_.geometry.belt_velocity;
  line_scan_velocity_ = c_.detection.mean_particle_velocity > 0.0 ? c_.detection.mean_particle_velocity
                                                                    : measured_velocity_;
  if (c_.arrangement_source != ArrangementSource::kOptimiseAtMeasuredVelocity) return Arrange(arrangement_);
  std::vector<double> per_material(c_.materials.size(), measured_velocity_);
  for (size_t m = 0; m < c_.materials.size(); ++m) {
    if (warmup_velocity_count_[m] > 0.0) per_material[m] = warmup_velocity_sum_[m] / warmup_velocity_count_[m];
  }
  AdjustmentRow row;
  if (EngineError e = OptimiseArrangement(c_, shapes_, per_material, &row); !e.ok()) {
    e.message = "sorting: optimising the arrangement at the measured particle velocity: " + e.message;
    return e;
  }
  adjustment_row_ = row;
  optimised_ = true;
  out->adjustment_row = row;
  return Arrange(ArrangementFromRow(c_, row));
}

void SortingRunner::SampleRates(double t, SortingRunResult* out) {
  const SortingRates r = ComputeSortingRates(fates_.tally());
  RateSampleRow s;
  s.time = t;
  s.reject_with_fate = r.reject.with_fate;
  s.accept_with_fate = r.accept.with_fate;
  s.tnr = r.reject.right_container.rate;
  s.tnr_lo = r.reject.right_container.ci95.lower;
  s.tnr_hi = r.reject.right_container.ci95.upper;
  s.tpr = r.accept.right_container.rate;
  s.tpr_lo = r.accept.right_container.ci95.lower;
  s.tpr_hi = r.accept.right_container.ci95.upper;
  s.activations = valves_.counters().activations - commands_before_warmup_;
  out->rate_series.push_back(s);
}

std::string SortingRunner::ProgressDetail(double t) const {
  std::string d = Format("t=%.2f s", t);
  if (!counting_) return d + " warm-up";
  const SortingRates r = ComputeSortingRates(fates_.tally());
  for (const auto& [name, cls] : {std::pair{"TNR", &r.reject}, std::pair{"TPR", &r.accept}}) {
    const RateEstimate& e = cls->right_container;
    if (e.total == 0) continue;
    d += Format(" %s %.1f%% [%.1f, %.1f] n=%lld", name, 100 * e.rate, 100 * e.ci95.lower, 100 * e.ci95.upper, e.total);
  }
  return d;
}

EngineError SortingRunner::Snapshot(dem::SnapshotSink* sink) {
  const dem::DemState& s = world_.state();
  dem::ParticleSnapshot f;
  f.time = s.time;
  for (size_t c = 0; c < s.size(); ++c) {
    const dem::ClumpShape& shape = shapes_.shapes[s.shape[c]];
    const Eigen::Vector3d w = s.orientation[c] * s.body_rate[c];
    for (size_t k = 0; k < shape.radii.size(); ++k) {
      const Eigen::Vector3d r = s.orientation[c] * shape.offsets[k];
      f.centre.push_back(s.position[c] + r);
      f.radius.push_back(shape.radii[k]);
      f.velocity.push_back(s.velocity[c] + w.cross(r));
      f.clump_id.push_back(s.id[c]);
      f.material.push_back(shapes_.material_of_shape[s.shape[c]]);
    }
  }
  return sink->Write(f);
}

EngineError SortingRunner::Run(RunObserver& observer, dem::SnapshotSink* snapshots, double snapshot_interval,
                               SortingRunResult* out) {
  const auto t0 = Clock::now();
  if (EngineError e = ValveBank::Build(ValveBankConfigOf(c_), &valves_); !e.ok()) return e;
  drag_.SetValves(&valves_, c_.valves.permanently_open);
  noise_.position_sigma = c_.detection.position_noise;
  noise_.misclassification_rate = 0.0;  // per particle, NoteNewParticles
  warmup_velocity_sum_.assign(c_.materials.size(), 0.0);
  warmup_velocity_count_.assign(c_.materials.size(), 0.0);
  if (EngineError e = Arrange(c_.arrangement); !e.ok()) return e;
  if (c_.valves.permanently_open || !c_.prune_unused_subsystems) EnsureJets(0.0);
  if (EngineError e = PlaceParticles(); !e.ok()) return e;
  if (snapshots) {
    std::vector<std::string> names;
    for (const SortingMaterial& m : c_.materials) names.push_back(m.name);
    if (EngineError e = snapshots->Begin(names); !e.ok()) return e;
  }

  const double dt = c_.dem.time_step;
  const long long steps = std::llround(c_.duration / dt);
  const long long warmup_steps = std::llround(c_.warmup / dt);
  const long long sample_every = std::max(1LL, std::llround(c_.rate_sample_interval / dt));
  const long long snapshot_every = snapshot_interval > 0.0 ? std::max(1LL, std::llround(snapshot_interval / dt)) : 0;
  const long long report_every = std::max(1LL, steps / 200);
  const long long forget_every = std::max(1LL, std::llround(0.05 / dt));
  RunProgress progress;
  progress.step_count = steps;
  if (warmup_steps == 0) {
    if (EngineError e = Optimise(out); !e.ok()) return e;
    counting_ = true;
  }
  long long k = 1;
  for (; k <= steps; ++k) {
    const double t_prev = world_.state().time;
    if (EngineError e = world_.Step(); !e.ok()) {
      e.message = Format("sorting run v_belt = %.3g m/s: ", c_.geometry.belt_velocity) + e.message;
      return e;
    }
    const double t = world_.state().time;
    NoteNewParticles();
    if (!c_.valves.permanently_open) Sense(t_prev, t);
    DecideFates(t);
    if (k == warmup_steps) {
      if (EngineError e = Optimise(out); !e.ok()) return e;
      counting_ = true;
      commands_before_warmup_ = valves_.counters().activations;
    }
    if (k % forget_every == 0) valves_.Forget(t - 0.02);
    if (counting_ && (k - warmup_steps) % sample_every == 0) {
      SampleRates(t, out);
      if (c_.target_interval_width > 0.0 &&
          RatesWithinTarget(ComputeSortingRates(fates_.tally()), c_.target_interval_width, kMinFatesForTarget)) {
        out->summary.stopped_at_target = true;
        break;
      }
    }
    if (snapshots && snapshot_every > 0 && k % snapshot_every == 0) {
      if (EngineError e = Snapshot(snapshots); !e.ok()) return e;
    }
    if (k % report_every == 0) {
      if (observer.ShouldStop()) return EngineError::Cancelled();
      progress.fraction = static_cast<double>(k) / static_cast<double>(steps);
      progress.step_index = k;
      progress.detail = ProgressDetail(t);
      progress.elapsed_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      observer.OnProgress(progress);
    }
  }
  Finish(std::chrono::duration<double>(Clock::now() - t0).count(), out);
  return Recheck(out);
}

// A sample of the particles that cleared the edge and got a fate (those still in flight at
// the end are in no rate), drawn with a generator of its own so that the run's draws (and
// so its results) do not depend on the sample size.
EngineError SortingRunner::Recheck(SortingRunResult* out) {
  std::vector<FlightStart> sample;
  for (FlightStart& f : flight_starts_) {
    f.run_fate = info_[f.id].fate;
    if (f.run_fate != Fate::kInFlight) sample.push_back(f);
  }
  std::mt19937_64 pick(c_.seed ^ 0x7ec4'ec4f'11e5ULL);
  const size_t n = std::min(sample.size(), static_cast<size_t>(std::max(0, c_.recheck_sample)));
  for (size_t k = 0; k < n; ++k) {
    std::uniform_int_distribution<size_t> d(k, sample.size() - 1);
    std::swap(sample[k], sample[d(pick)]);
  }
  sample.resize(n);
  const FlightScene scene{&c_, &shapes_, capture_.get(), bar_.get(), &valves_.log()};
  return RecheckFlights(scene, model_, sample, &out->error_budget);
}

void SortingRunner::Finish(double wall_seconds, SortingRunResult* out) {
  const double t = world_.state().time;
  // Particles still in the scene that left the belt or were commanded are in flight.
  const dem::DemState& s = world_.state();
  for (size_t c = 0; c < s.size(); ++c) {
    const uint32_t id = s.id[c];
    ParticleInfo& info = info_[id];
    if (info.has_fate || !(s.position[c].x() > c_.detection.detect_x)) continue;
    RecordFate(id, Fate::kInFlight, t);
  }
  const SortingRates r = ComputeSortingRates(fates_.tally());
  out->rates.clear();
  for (const auto& [name, cls, container] :
       {std::tuple{"reject", &r.reject, &r.reject_container}, std::tuple{"accept", &r.accept, &r.accept_container}}) {
    if (cls->with_fate + cls->in_flight == 0) continue;
    RateRow row;
    row.particle_class = name;
    row.with_fate = cls->with_fate;
    row.correct = cls->right_container.count;
    row.wrong = cls->wrong_container.count;
    row.lost = cls->lost.count;
    row.in_flight = cls->in_flight;
    row.rate = cls->right_container.rate;
    row.rate_lo = cls->right_container.ci95.lower;
    row.rate_hi = cls->right_container.ci95.upper;
    row.wrong_share = cls->wrong_container.rate;
    row.lost_share = cls->lost.rate;
    row.mass_recovery = cls->mass_recovery;
    row.purity = container->purity;
    out->rates.push_back(row);
  }
  out->fates = std::move(fate_rows_);
  const auto& log = valves_.log();
  out->nozzle_log.reserve(log.size());
  for (const ValveCommand& v : log) {
    out->nozzle_log.push_back({v.nozzle, v.particle, v.issued_at, v.requested_start, v.requested_end,
                               v.effective_start, v.effective_end, v.narrowed, v.blocked, v.merged});
  }
  SortingSummary& m = out->summary;
  m.belt_velocity = c_.geometry.belt_velocity;
  m.mass_flow = c_.mass_flow;
  m.model = SortingModelName(c_.model);
  m.valve_mode = ValveModeName(c_.valves.mode);
  m.measured_particle_velocity = measured_velocity_;
  m.line_scan_velocity = c_.model == SortingModelKind::kLineScan ? line_scan_velocity_ : kNaN;
  m.arrangement = arrangement_;
  m.arrangement_optimised = optimised_;
  m.inserted = inlet_ ? inlet_->inserted() : 0;
  m.inserted += static_cast<long long>(c_.particles.size());
  long long activations = 0, narrowed = 0, blocked = 0, merged = 0, commands = 0;
  for (const ValveCommand& v : log) {
    if (v.issued_at < c_.warmup) continue;
    ++commands;
    activations += v.blocked ? 0 : 1;
    narrowed += v.narrowed ? 1 : 0;
    blocked += v.blocked ? 1 : 0;
    merged += v.merged ? 1 : 0;
  }
  m.activations = activations;
  m.narrowed = narrowed;
  m.blocked = blocked;
  m.merged = merged;
  m.narrowed_share = commands > 0 ? static_cast<double>(narrowed) / static_cast<double>(commands) : kNaN;
  if (tracker_) {
    m.tracks_started = tracker_->counters().started;
    m.tracks_dropped = tracker_->counters().dropped;
  }
  m.simulated_time = t;
  const dem::StepProfile& prof = world_.profile();
  m.subsystems.feed_inlet = inlet_ != nullptr;
  m.subsystems.tracker = tracker_ != nullptr;
  m.subsystems.jets = bar_ != nullptr;
  m.subsystems.jets_built_at = jets_built_at_;
  m.subsystems.fluid_seconds = prof.seconds[static_cast<size_t>(dem::Stage::kForcing)];
  m.subsystems.coupled_clump_steps = drag_.coupled_clump_steps();
  m.steps = prof.steps;
  m.sphere_steps = prof.sphere_steps;
  m.wall_time_seconds = wall_seconds;
  m.sphere_steps_per_second = wall_seconds > 0.0 ? static_cast<double>(prof.sphere_steps) / wall_seconds : 0.0;
  out->threads = c_.threads;
}

}  // namespace

EngineError RunSorting(const SortingRunConfig& config, RunObserver& observer, SortingRunResult* out,
                       dem::SnapshotSink* snapshots, double snapshot_interval) {
  if (EngineError e = ValidateSortingRun(config); !e.ok()) return e;
  if (snapshot_interval > 0.0 && snapshots == nullptr) {
    return EngineError::Invalid("sorting.snapshot_interval: set, but nobody receives the snapshots");
  }
  const SortingShapes shapes = BuildSortingShapes(config);
  dem::DemModel model;
  if (EngineError e = BuildSortingModel(config, shapes, &model); !e.ok()) return e;
  SortingRunResult result;
  SortingRunner runner(config, shapes, model);
  if (EngineError e = runner.Run(observer, snapshots, snapshot_interval, &result); !e.ok()) return e;
  result.warnings = FeedOccupancyWarnings(config, shapes);
  *out = std::move(result);
  return EngineError::Ok();
}

}  // namespace sorter::engine::sorting
