#include "engine/sorting/run/sorting_run.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <tuple>
#include <utility>

#include "engine/core/state_stream.h"
#include "engine/dem/transport/config_fingerprint.h"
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
#include "engine/sorting/run/shadow_predictions.h"
#include "engine/sorting/run/snapshot_scene.h"
#include "engine/sorting/run/sorting_setup.h"
#include "engine/sorting/run/sorting_shapes.h"
#include "engine/sorting/valves/valve_bank.h"
#include "engine/core/format.h"
#include "engine/core/scoped_seconds.h"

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
  bool line_seen = false;       // its centroid crossed the detection line (line scan, ICV)
  int commands = 0;
  bool has_fate = false;
  double edge_velocity = kNaN;
  Fate fate = Fate::kInFlight;
  bool cleared_edge = false;    // noted as a candidate for the error budget's recheck
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
};


// --- checkpoints (docs/checkpoints.md) --------------------------------------------------
//
// The state, in this order (the reader follows it):
//   header      engine version, layout version, step, step count, time, threads, config
//               fingerprint: InspectSortingState reads this part alone
//   DEM world   dem_world_state.cc (clumps, contact history, neighbour list, counters)
//   feed inlet  its generator and what it fed
//   runner      generator, arrangement (and the optimiser's row), line-scan velocity,
//               jets built, valves, tracker, what is known of every particle, fates,
//               warm-up sums, counters, the drag forcing's counter
//   outputs     the partial rate series and adjustment row of the result
// Derived parts (the nozzle bar, the capture, the predictors, the tracker's config) are
// rebuilt from the config and the arrangement by Arrange, exactly as the run built them.

constexpr const char* kSortingStateKind = "sorting-run";
// Bumped when the layout changes; a state of another layout is refused.
constexpr uint32_t kSortingStateVersion = 2;  // 2: shadow predictions

void SaveArrangement(StateWriter* w, const SortingArrangement& a) {
  for (double v : {a.nozzle.x, a.nozzle.z, a.nozzle.jet_angle_deg, a.reject.x, a.reject.z, a.reject.opening_angle_deg,
                   a.reject.opening_length, a.reject.depth, a.accept.z, a.accept.opening_width, a.accept.depth,
                   a.accept_x, a.activation_x, a.activation_duration}) {
    w->Pod(v);
  }
}

bool LoadArrangement(StateReader* r, SortingArrangement* a) {
  for (double* v : {&a->nozzle.x, &a->nozzle.z, &a->nozzle.jet_angle_deg, &a->reject.x, &a->reject.z,
                    &a->reject.opening_angle_deg, &a->reject.opening_length, &a->reject.depth, &a->accept.z,
                    &a->accept.opening_width, &a->accept.depth, &a->accept_x, &a->activation_x,
                    &a->activation_duration}) {
    if (!r->Pod(v)) return false;
  }
  return true;
}

void SaveAdjustmentRow(StateWriter* w, const AdjustmentRow& a) {
  w->String(a.material);
  for (double v : {a.belt_velocity, a.particle_velocity, a.d_alpha_deg, a.d_beta_deg, a.d_x_c, a.d_x_n, a.alpha_deg,
                   a.beta_deg, a.x_c, a.x_n, a.activation_duration, a.activation_offset, a.edge_x, a.activation_x,
                   a.accept_x, a.objective_geometry, a.objective_timing, a.term_distance, a.term_crossing,
                   a.term_angle, a.deflection_angle_deg}) {
    w->Pod(v);
  }
  for (int v : {a.particle_count, a.hits_geometry, a.hits_timing, a.generations_geometry, a.generations_timing}) {
    w->Pod<int32_t>(v);
  }
  w->Pod<int64_t>(a.evaluations);
}

bool LoadAdjustmentRow(StateReader* r, AdjustmentRow* a) {
  if (!r->String(&a->material)) return false;
  for (double* v : {&a->belt_velocity, &a->particle_velocity, &a->d_alpha_deg, &a->d_beta_deg, &a->d_x_c, &a->d_x_n,
                    &a->alpha_deg, &a->beta_deg, &a->x_c, &a->x_n, &a->activation_duration, &a->activation_offset,
                    &a->edge_x, &a->activation_x, &a->accept_x, &a->objective_geometry, &a->objective_timing,
                    &a->term_distance, &a->term_crossing, &a->term_angle, &a->deflection_angle_deg}) {
    if (!r->Pod(v)) return false;
  }
  for (int* v : {&a->particle_count, &a->hits_geometry, &a->hits_timing, &a->generations_geometry,
                 &a->generations_timing}) {
    int32_t x = 0;
    if (!r->Pod(&x)) return false;
    *v = x;
  }
  int64_t evaluations = 0;
  if (!r->Pod(&evaluations)) return false;
  a->evaluations = evaluations;
  return true;
}

// What the state must belong to: every config value the run reads (threads apart: the
// resumed run takes them from the state) and the shapes built from the libraries. A
// gridded field (imported CFD) is identified by its presence only.
uint64_t ConfigFingerprint(const SortingRunConfig& c, const SortingShapes& shapes) {
  StateWriter w("sorting-config");
  dem::WriteSceneGeometryFingerprint(c.geometry, &w);
  w.Vector(c.materials, [](StateWriter& o, const SortingMaterial& m) {
    o.String(m.name);
    o.String(m.pair_code);
    o.Pod(m.mass_fraction);
    o.Bool(m.reject);
    o.Size(m.library.templates.size());
  });
  w.Vector(shapes.shapes, [](StateWriter& o, const dem::ClumpShape& s) {
    o.DenseVector(s.offsets);
    o.PodVector(s.radii);
    o.Pod(s.mass);
    o.Dense(s.principal_moments);
    o.Pod<int32_t>(s.material);
  });
  w.Pod(c.mass_flow);
  w.Vector(c.particles, [](StateWriter& o, const SortingParticle& p) {
    o.Pod<int32_t>(p.material);
    o.Pod<int32_t>(p.template_index);
    o.Dense(p.position);
    o.Dense(p.velocity);
  });
  dem::WriteDemSettingsFingerprint(c.dem, c.gravity, &w);
  w.Dense(c.feed_box.min);
  w.Dense(c.feed_box.max);
  w.Bool(c.field != nullptr);
  w.Pod<int32_t>(c.nozzle_count);
  for (double v : {c.nozzle_pitch, c.air_density, c.air_viscosity}) w.Pod(v);
  w.Pod<int32_t>(static_cast<int32_t>(c.drag_area));
  w.Pod<int32_t>(static_cast<int32_t>(c.arrangement_source));
  w.Pod<int32_t>(static_cast<int32_t>(c.containers));
  SaveArrangement(&w, c.arrangement);
  w.Pod<int32_t>(static_cast<int32_t>(c.model));
  const DetectionSettings& d = c.detection;
  for (double v : {d.detect_x, d.camera_length, d.frame_rate, d.mean_particle_velocity, d.position_noise,
                   d.misclassification, d.tracking_measurement_sigma}) {
    w.Pod(v);
  }
  w.Pod<int32_t>(d.max_nozzles);
  w.Pod<int32_t>(static_cast<int32_t>(c.valves.mode));
  w.Pod(c.valves.open_lag);
  w.Pod(c.valves.close_lag);
  w.Pod<int32_t>(static_cast<int32_t>(c.valves.lagged_overlap));
  w.Bool(c.valves.permanently_open);
  for (double v : {c.duration, c.warmup, c.rate_sample_interval, c.target_interval_width}) w.Pod(v);
  w.Pod(c.seed);
  w.Bool(c.prune_unused_subsystems);
  w.Pod<int32_t>(c.recheck_sample);
  w.Bool(c.shadow_predictions);
  return StateChecksum(w.Finish());
}

// The header, shared by LoadState and InspectSortingState.
struct StateHeader {
  std::string engine_version;
  uint32_t version = 0;
  int64_t step = 0, step_count = 0;
  double time = 0.0;
  int32_t threads = 0, adjustment_threads = 0;
  uint64_t fingerprint = 0;
};

EngineError ReadStateHeader(StateReader* r, StateHeader* h) {
  if (!ReadVersionedSection(r, "sorting_run", "sorting", kSortingStateVersion, &h->engine_version)) return r->error();
  h->version = kSortingStateVersion;
  if (!r->Pod(&h->step) || !r->Pod(&h->step_count) || !r->Pod(&h->time) || !r->Pod(&h->threads) ||
      !r->Pod(&h->adjustment_threads) || !r->Pod(&h->fingerprint)) {
    return r->error();
  }
  return EngineError::Ok();
}

// The sorter's stages inside the world's control stage (dem::StepControl).
enum class SorterStage { kSense = 0, kActuate, kFates, kCount };
constexpr const char* kSorterStageNames[] = {"control.sense", "control.actuate", "control.fates"};

class SortingRunner final : public dem::StepControl {
 public:
  SortingRunner(const SortingRunConfig& c, const SortingShapes& shapes, const dem::DemModel& model)
      : c_(c),
        shapes_(shapes),
        model_(model),
        world_(model, c.threads),
        drag_(shapes, fluid::AirProperties{c.air_density, c.air_viscosity}, c.drag_area),
        rng_(c.seed ^ 0x50a7'1e55'eedULL),
        shadow_rng_(c.seed ^ 0x5ad0'3b1e'd1c7ULL) {
    if (c.mass_flow > 0.0) {
      inlet_ = std::make_unique<dem::FeedInlet>(model, dem::FeedInletConfig{c.feed_box, c.mass_flow, shapes.components,
                                                                            c.seed, 20});
      world_.AddSource(inlet_.get());
    }
    world_.AddControl(this);
    for (const dem::ClumpShape& shape : shapes.shapes) {
      double r = 0.0;
      for (size_t k = 0; k < shape.radii.size(); ++k) r = std::max(r, shape.offsets[k].norm() + shape.radii[k]);
      bounding_radius_.push_back(r);
    }
  }

  // `resume`: a state SaveState wrote for this config, or null for a fresh run.
  EngineError Run(RunObserver& observer, dem::SnapshotSink* snapshots, double snapshot_interval,
                  const std::string* resume, SortingRunResult* out);

  // The world's control stage, every step: new particles classified, the camera or line
  // sensed and its predictions turned into valve commands (actuate, timed apart), fates
  // of what left the belt, and the captured clumps removed.
  EngineError Control(double t_prev, double t, dem::DemWorld* world) override;

 private:
  // The run's whole state after `step` of `step_count` steps, with the partial outputs
  // (rate series, adjustment row) from *partial (docs/checkpoints.md).
  std::string SaveState(long long step, long long step_count, const SortingRunResult& partial) const;
  // The inverse, into a runner just constructed (and its valves built): sets *step and the
  // partial outputs. InvalidConfig "state: ..." when the bytes do not fit.
  EngineError LoadState(const std::string& bytes, long long step_count, long long* step, SortingRunResult* partial);
  EngineError PlaceParticles();
  EngineError Arrange(const SortingArrangement& a);
  void EnsureJets(double t);
  void BuildJets();
  std::shared_ptr<const fluid::SingleNozzleField> JetField() const;
  EngineError Optimise(SortingRunResult* out);
  void NoteNewParticles();
  void Sense(double t_prev, double t);
  void SenseCamera(double t_prev, double t);
  void SenseLine(double t_prev, double t);
  void Shadow(SortingModelKind model, const ArrivalPrediction& p);
  void Actuate(const ArrivalPrediction& p, double now);
  void DecideFates(double t_prev, double t);
  void NoteWarmupEnd();
  void RecordFate(uint32_t id, Fate fate, double t);
  void SampleRates(double t, SortingRunResult* out);
  EngineError Snapshot(dem::SnapshotSink* sink);
  // After the last frame: the scene (snapshot_scene.h) and every particle's final fate.
  EngineError SnapshotEnd(dem::SnapshotSink* sink);
  Measurement Measure(size_t c, uint32_t id, std::mt19937_64* rng);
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
  // The noise of the models that do not fire (shadow predictions) draws from its own
  // generator, so that the firing model's results do not depend on the shadows.
  std::mt19937_64 shadow_rng_;

  SortingArrangement arrangement_;
  bool optimised_ = false;
  AdjustmentRow adjustment_row_;
  // The jets (field, bar, drag forcing) exist only once a valve is commanded (or the bar
  // is permanently open): a run that never fires spends no time and memory on air.
  fluid::NozzleBarConfig bar_config_;
  std::unique_ptr<fluid::NozzleBar> bar_;
  double jets_built_at_ = kNaN;
  std::unique_ptr<ContainerCapture> capture_;
  // By particle id: the nozzle of its latest valve command (-1 none), for snapshots only.
  // Not in checkpoints: a run that writes snapshots takes none.
  std::vector<int> target_nozzle_;
  ValveBank valves_;
  NozzleBarLayout layout_;
  std::optional<LineScanPredictor> line_scan_;
  std::optional<IcvPredictor> icv_;
  std::unique_ptr<Tracker> tracker_;
  DetectionNoise noise_;
  std::unique_ptr<ShadowPredictions> shadow_;  // null unless c.shadow_predictions
  long long gate_misses_at_warmup_ = 0, tracks_started_at_warmup_ = 0;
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
  long long sphere_steps_at_start_ = 0;  // DEM sphere-steps before this attempt (resumed runs)
  long long steps_at_start_ = 0;         // and steps
  std::array<double, static_cast<size_t>(SorterStage::kCount)> sorter_seconds_{};  // wall time
  double optimise_seconds_ = 0.0;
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
  capture_ = std::make_unique<ContainerCapture>(ContainerCaptureConfigOf(c_, a));
  layout_ = NozzleBarLayout{c_.nozzle_count, c_.nozzle_pitch, bar.y_centre - half_bar};
  const double v_line = line_scan_velocity_ > 0.0 ? line_scan_velocity_ : c_.geometry.belt_velocity;
  line_scan_.reset();
  icv_.reset();
  // The firing model's predictor, and with shadow predictions the other two as well.
  const bool all = c_.shadow_predictions;
  if (all || c_.model == SortingModelKind::kLineScan) {
    line_scan_ = LineScanPredictor{c_.detection.detect_x, a.activation_x, v_line};
    if (EngineError e = ValidateLineScanPredictor(*line_scan_); !e.ok()) return e;
  }
  if (all || c_.model == SortingModelKind::kIdealConstantVelocity) {
    icv_ = IcvPredictor{c_.detection.detect_x, a.activation_x};
    if (EngineError e = ValidateIcvPredictor(*icv_); !e.ok()) return e;
  }
  if (all || c_.model == SortingModelKind::kTracking) {
    TrackerConfig t = TrackerConfigFor(c_, a.activation_x, v_line);
    const EngineError e = ValidateTrackerConfig(t);
    // A camera the firing model does not use may be unfit for tracking (the scenario checks
    // the frame rate only for the tracking model): then there is no tracking shadow.
    if (!e.ok() && c_.model == SortingModelKind::kTracking) return e;
    if (!e.ok()) {
      tracker_.reset();
    } else if (tracker_) {
      // Re-arranged at the end of the warm-up: the tracks in the camera area go on.
      tracker_->Reconfigure(t);
    } else {
      tracker_ = std::make_unique<Tracker>(t);
    }
  }
  return EngineError::Ok();
}

// The imported grid field when the scenario gives one, else the analytic jet.
std::shared_ptr<const fluid::SingleNozzleField> SortingRunner::JetField() const {
  if (c_.field) return c_.field;
  return std::make_shared<fluid::AnalyticTwinJetField>(c_.jet);
}

void SortingRunner::BuildJets() {
  bar_ = std::make_unique<fluid::NozzleBar>(bar_config_, JetField());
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

Measurement SortingRunner::Measure(size_t c, uint32_t id, std::mt19937_64* rng) {
  const dem::DemState& s = world_.state();
  const dem::ClumpShape& shape = shapes_.shapes[s.shape[c]];
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (size_t k = 0; k < shape.radii.size(); ++k) {
    const double y = s.position[c].y() + (s.orientation[c] * shape.offsets[k]).y();
    lo = std::min(lo, y - shape.radii[k]);
    hi = std::max(hi, y + shape.radii[k]);
  }
  Measurement m{id, s.position[c].x(), s.position[c].y(), hi - lo, info_[id].classified_reject};
  if (noise_.position_sigma > 0.0) ApplyNoise(noise_, &m, rng);
  return m;
}

// Line scan and ICV see a particle once, when its centroid crosses the detection line
// during a step (time interpolated linearly inside the step); the camera of the tracking
// model takes frames of the whole area.
void SortingRunner::Sense(double t_prev, double t) {
  if (tracker_) SenseCamera(t_prev, t);
  if (line_scan_ || icv_) SenseLine(t_prev, t);
}

void SortingRunner::Shadow(SortingModelKind model, const ArrivalPrediction& p) {
  if (!shadow_ || !counting_ || p.particle >= info_.size() || info_[p.particle].shape < 0) return;
  const int material = shapes_.material_of_shape[info_[p.particle].shape];
  shadow_->Record(model, model == c_.model, p, c_.materials[material].name);
}

void SortingRunner::SenseCamera(double t_prev, double t) {
  const dem::DemState& s = world_.state();
  const double xd = c_.detection.detect_x;
  const bool fires = c_.model == SortingModelKind::kTracking;
  const double period = 1.0 / c_.detection.frame_rate;
  // A frame at every multiple of the period that falls inside this step.
  const long long frame = static_cast<long long>(std::floor(t / period));
  if (static_cast<double>(frame) * period <= t_prev) return;
  std::vector<Measurement> seen;
  const double x_lo = xd - c_.detection.camera_length;
  for (size_t c = 0; c < s.size(); ++c) {
    const Eigen::Vector3d& p = s.position[c];
    if (p.x() < x_lo || p.x() > xd || p.z() > 0.05) continue;
    seen.push_back(Measure(c, s.id[c], fires ? &rng_ : &shadow_rng_));
    if (fires) info_[s.id[c]].detected = true;
    if (shadow_ && counting_) shadow_->NoteCameraParticle(s.id[c]);
  }
  std::vector<ArrivalPrediction> predictions;
  tracker_->Frame(t, seen, &predictions);
  const std::vector<EndedTrack> ended = tracker_->TakeEndedTracks();
  if (shadow_ && counting_) shadow_->NoteEndedTracks(ended);
  for (const ArrivalPrediction& p : predictions) {
    Shadow(SortingModelKind::kTracking, p);
    if (fires) Actuate(p, t);
  }
}

void SortingRunner::SenseLine(double t_prev, double t) {
  const dem::DemState& s = world_.state();
  const double xd = c_.detection.detect_x;
  const bool fires = c_.model != SortingModelKind::kTracking;
  for (size_t c = 0; c < s.size(); ++c) {
    const uint32_t id = s.id[c];
    ParticleInfo& info = info_[id];
    const double x0 = info.previous.x(), x1 = s.position[c].x();
    if (info.line_seen || !(x0 < xd && x1 >= xd)) continue;
    const double f = (xd - x0) / (x1 - x0);
    const double t_cross = t_prev + f * (t - t_prev);
    info.line_seen = true;
    if (fires) info.detected = info.predicted = true;
    const Measurement m = Measure(c, id, fires ? &rng_ : &shadow_rng_);
    if (line_scan_) {
      const ArrivalPrediction p = line_scan_->Predict(t_cross, m);
      Shadow(SortingModelKind::kLineScan, p);
      if (c_.model == SortingModelKind::kLineScan) Actuate(p, t);
    }
    if (icv_) {
      if (auto p = icv_->Predict(t_cross, m, s.velocity[c].x(), s.velocity[c].y())) {
        Shadow(SortingModelKind::kIdealConstantVelocity, *p);
        if (c_.model == SortingModelKind::kIdealConstantVelocity) Actuate(*p, t);
      }
    }
  }
}

void SortingRunner::Actuate(const ArrivalPrediction& p, double now) {
  if (p.particle < info_.size()) info_[p.particle].predicted = true;
  if (!p.reject) return;
  ScopedSeconds timer(&sorter_seconds_[static_cast<size_t>(SorterStage::kActuate)]);
  const std::vector<int> nozzles = ChooseNozzles(layout_, p.y_at_arrival, p.y_extent, c_.detection.max_nozzles);
  const double start = std::max(p.arrival_time, now);
  if (!nozzles.empty()) EnsureJets(now);
  for (int n : nozzles) {
    // Validated inputs make Command's refusals impossible; a refusal would be a bug here,
    // so it is not silently dropped but shows as a missing log row in the tests.
    if (valves_.Command(n, p.particle, start, start + arrangement_.activation_duration, now).ok() &&
        p.particle < info_.size()) {
      ++info_[p.particle].commands;
      if (target_nozzle_.size() <= p.particle) target_nozzle_.resize(p.particle + 1, -1);
      target_nozzle_[p.particle] = n;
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

// The tracker's diagnostics count from here (shadow_predictions.h).
void SortingRunner::NoteWarmupEnd() {
  if (!tracker_) return;
  gate_misses_at_warmup_ = tracker_->counters().gate_misses;
  tracks_started_at_warmup_ = tracker_->counters().started;
}

void SortingRunner::DecideFates(double t_prev, double t) {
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
    const double xa = arrangement_.activation_x;
    if (shadow_ && counting_ && info.previous.x() < xa && p.x() >= xa) {
      const double f = (xa - info.previous.x()) / (p.x() - info.previous.x());
      shadow_->NoteArrival(id, t_prev + f * (t - t_prev), info.previous.y() + f * (p.y() - info.previous.y()));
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

EngineError SortingRunner::Control(double t_prev, double t, dem::DemWorld*) {
  double& sense = sorter_seconds_[static_cast<size_t>(SorterStage::kSense)];
  const double& actuate = sorter_seconds_[static_cast<size_t>(SorterStage::kActuate)];
  const double actuate_before = actuate;
  {
    ScopedSeconds timer(&sense);
    NoteNewParticles();
    if (!c_.valves.permanently_open) Sense(t_prev, t);
  }
  sense -= actuate - actuate_before;  // the valve commands inside sensing are timed apart (Actuate)
  ScopedSeconds timer(&sorter_seconds_[static_cast<size_t>(SorterStage::kFates)]);
  DecideFates(t_prev, t);
  return EngineError::Ok();
}

EngineError SortingRunner::Optimise(SortingRunResult* out) {
  ScopedSeconds timer(&optimise_seconds_);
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
      f.particle_class.push_back(s.id[c] < info_.size() && info_[s.id[c]].reject ? 1 : 0);
      f.target_nozzle.push_back(s.id[c] < target_nozzle_.size() ? target_nozzle_[s.id[c]] : -1);
    }
  }
  valves_.Fractions(s.time, &f.nozzle_open);
  return sink->Write(f);
}

EngineError SortingRunner::SnapshotEnd(dem::SnapshotSink* sink) {
  // The bar as it stands at the end; a run that never fired has built no jets, so the
  // scene gets a bar of its own (the same config and field).
  std::unique_ptr<fluid::NozzleBar> own;
  const fluid::NozzleBar* bar = bar_.get();
  if (!bar) {
    own = std::make_unique<fluid::NozzleBar>(bar_config_, JetField());
    bar = own.get();
  }
  const dem::SnapshotScene scene = BuildSortingSnapshotScene(
      model_.config(), capture_->config(), c_.containers == ContainerModel::kWalled, *bar);
  if (EngineError e = sink->WriteScene(scene); !e.ok()) return e;
  std::vector<std::string> names;
  for (int f = 0; f < kFateCount; ++f) names.emplace_back(FateName(static_cast<Fate>(f)));
  std::vector<std::pair<uint32_t, int>> fates;
  for (uint32_t id = 0; id < info_.size(); ++id) {
    if (info_[id].shape < 0) continue;
    fates.emplace_back(id, static_cast<int>(info_[id].has_fate ? info_[id].fate : Fate::kInFlight));
  }
  return sink->LabelParticles("fate", names, fates);
}

EngineError SortingRunner::Run(RunObserver& observer, dem::SnapshotSink* snapshots, double snapshot_interval,
                               const std::string* resume, SortingRunResult* out) {
  const auto t0 = Clock::now();
  if (EngineError e = ValveBank::Build(ValveBankConfigOf(c_), &valves_); !e.ok()) return e;
  drag_.SetValves(&valves_, c_.valves.permanently_open);
  noise_.position_sigma = c_.detection.position_noise;
  noise_.misclassification_rate = 0.0;  // per particle, NoteNewParticles
  if (c_.shadow_predictions) shadow_ = std::make_unique<ShadowPredictions>();
  warmup_velocity_sum_.assign(c_.materials.size(), 0.0);
  warmup_velocity_count_.assign(c_.materials.size(), 0.0);
  const double dt = c_.dem.time_step;
  const long long steps = std::llround(c_.duration / dt);
  long long first_step = 1;
  if (resume != nullptr) {
    long long done = 0;
    if (EngineError e = LoadState(*resume, steps, &done, out); !e.ok()) return e;
    first_step = done + 1;
  } else {
    if (EngineError e = Arrange(c_.arrangement); !e.ok()) return e;
    if (c_.valves.permanently_open || !c_.prune_unused_subsystems) EnsureJets(0.0);
    if (EngineError e = PlaceParticles(); !e.ok()) return e;
  }
  sphere_steps_at_start_ = world_.profile().sphere_steps;
  steps_at_start_ = world_.profile().steps;
  if (snapshots) {
    std::vector<std::string> names;
    for (const SortingMaterial& m : c_.materials) names.push_back(m.name);
    if (EngineError e = snapshots->Begin(names); !e.ok()) return e;
  }

  const long long warmup_steps = std::llround(c_.warmup / dt);
  const long long sample_every = std::max(1LL, std::llround(c_.rate_sample_interval / dt));
  const long long snapshot_every = snapshot_interval > 0.0 ? std::max(1LL, std::llround(snapshot_interval / dt)) : 0;
  const long long report_every = std::max(1LL, steps / 200);
  const long long forget_every = std::max(1LL, std::llround(0.05 / dt));
  RunProgress progress;
  progress.step_count = steps;
  if (warmup_steps == 0 && resume == nullptr) {
    if (EngineError e = Optimise(out); !e.ok()) return e;
    counting_ = true;
    NoteWarmupEnd();
  }
  // A run that writes snapshots takes no checkpoints: the sink's state is not in them.
  const bool can_checkpoint = snapshots == nullptr;
  for (long long k = first_step; k <= steps; ++k) {
    // The step runs the sorter too, at its control stage (Control).
    if (EngineError e = world_.Step(); !e.ok()) {
      e.message = Format("sorting run v_belt = %.3g m/s: ", c_.geometry.belt_velocity) + e.message;
      return e;
    }
    const double t = world_.state().time;
    if (k == warmup_steps) {
      if (EngineError e = Optimise(out); !e.ok()) return e;
      counting_ = true;
      commands_before_warmup_ = valves_.counters().activations;
      NoteWarmupEnd();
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
      progress.sphere_steps = world_.profile().sphere_steps - sphere_steps_at_start_;
      observer.OnProgress(progress);
    }
    // A safe point: step k is complete, and the next iteration reads nothing else.
    if (can_checkpoint && k < steps && observer.ShouldCheckpoint()) observer.OnCheckpoint(SaveState(k, steps, *out), t);
  }
  if (snapshots) {
    if (EngineError e = SnapshotEnd(snapshots); !e.ok()) return e;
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


std::string SortingRunner::SaveState(long long step, long long step_count, const SortingRunResult& partial) const {
  StateWriter w(kSortingStateKind);
  WriteVersionedSection(&w, "sorting_run", kSortingStateVersion);
  w.Pod<int64_t>(step);
  w.Pod<int64_t>(step_count);
  w.Pod(world_.state().time);
  w.Pod<int32_t>(c_.threads);
  w.Pod<int32_t>(c_.adjustment.threads);
  w.Pod(ConfigFingerprint(c_, shapes_));

  world_.SaveState(&w);
  w.Bool(inlet_ != nullptr);
  if (inlet_) inlet_->SaveState(&w);

  w.Section("sorting_run.runner");
  w.Rng(rng_);
  SaveArrangement(&w, arrangement_);
  w.Bool(optimised_);
  SaveAdjustmentRow(&w, adjustment_row_);
  w.Pod(line_scan_velocity_);
  w.Pod(measured_velocity_);
  w.Bool(bar_ != nullptr);
  w.Pod(jets_built_at_);
  valves_.SaveState(&w);
  w.Bool(tracker_ != nullptr);
  if (tracker_) tracker_->SaveState(&w);
  w.Rng(shadow_rng_);
  w.Pod<int64_t>(gate_misses_at_warmup_);
  w.Pod<int64_t>(tracks_started_at_warmup_);
  w.Bool(shadow_ != nullptr);
  if (shadow_) shadow_->SaveState(&w);

  w.Section("sorting_run.particles");
  w.Vector(info_, [](StateWriter& o, const ParticleInfo& p) {
    o.Pod<int32_t>(p.shape);
    o.Bool(p.reject);
    o.Bool(p.classified_reject);
    o.Bool(p.detected);
    o.Bool(p.predicted);
    o.Bool(p.line_seen);
    o.Pod<int32_t>(p.commands);
    o.Bool(p.has_fate);
    o.Pod(p.edge_velocity);
    o.Pod<int32_t>(static_cast<int32_t>(p.fate));
    o.Bool(p.cleared_edge);
    o.Dense(p.previous);
  });
  w.Vector(flight_starts_, [](StateWriter& o, const FlightStart& f) {
    o.Pod(f.id);
    o.Pod<int32_t>(f.shape);
    o.Pod(f.time);
    o.Dense(f.position);
    o.Dense(f.velocity);
    o.Dense(f.orientation.coeffs());
    o.Dense(f.body_rate);
    o.Pod<int32_t>(static_cast<int32_t>(f.run_fate));
  });
  w.Size(removed_seen_);
  fates_.SaveState(&w);
  w.Vector(fate_rows_, [](StateWriter& o, const ParticleFateRow& f) {
    o.Pod(f.particle);
    o.String(f.material);
    o.Bool(f.reject);
    o.Bool(f.detected);
    o.Bool(f.classified_reject);
    o.Pod<int32_t>(f.commands);
    o.String(f.fate);
    o.Pod(f.time);
    o.Pod(f.mass);
    o.Pod(f.edge_velocity);
  });
  w.PodVector(warmup_velocity_sum_);
  w.PodVector(warmup_velocity_count_);
  w.Pod<int64_t>(commands_before_warmup_);
  w.Bool(counting_);
  w.Pod<int64_t>(drag_.coupled_clump_steps());

  w.Section("sorting_run.outputs");
  w.Vector(partial.rate_series, [](StateWriter& o, const RateSampleRow& r) {
    o.Pod(r.time);
    o.Pod<int64_t>(r.reject_with_fate);
    o.Pod<int64_t>(r.accept_with_fate);
    for (double v : {r.tnr, r.tnr_lo, r.tnr_hi, r.tpr, r.tpr_lo, r.tpr_hi}) o.Pod(v);
    o.Pod<int64_t>(r.activations);
  });
  SaveAdjustmentRow(&w, partial.adjustment_row);
  w.Section("sorting_run.end");
  return w.Finish();
}

EngineError SortingRunner::LoadState(const std::string& bytes, long long step_count, long long* step,
                                     SortingRunResult* partial) {
  StateReader r;
  if (EngineError e = StateReader::Open(bytes, kSortingStateKind, &r); !e.ok()) return e;
  StateHeader h;
  if (EngineError e = ReadStateHeader(&r, &h); !e.ok()) return e;
  if (h.fingerprint != ConfigFingerprint(c_, shapes_)) {
    r.Fail("the state belongs to another configuration (the config fingerprint differs)");
    return r.error();
  }
  if (h.step_count != step_count || h.step < 1 || h.step >= step_count) {
    r.Fail("step " + std::to_string(h.step) + " of " + std::to_string(h.step_count) + " does not fit a run of " +
           std::to_string(step_count) + " steps");
    return r.error();
  }
  if (h.threads != c_.threads || h.adjustment_threads != c_.adjustment.threads) {
    r.Fail("written with " + std::to_string(h.threads) + " threads, resumed with " + std::to_string(c_.threads));
    return r.error();
  }

  if (EngineError e = world_.LoadState(&r); !e.ok()) return e;
  bool has_inlet = false;
  if (!r.Bool(&has_inlet)) return r.error();
  if (has_inlet != (inlet_ != nullptr)) {
    r.Fail("the state's feed inlet does not match the config's mass flow");
    return r.error();
  }
  if (inlet_) {
    if (EngineError e = inlet_->LoadState(&r); !e.ok()) return e;
  }

  bool jets = false;
  if (!r.Section("sorting_run.runner") || !r.Rng(&rng_) || !LoadArrangement(&r, &arrangement_) ||
      !r.Bool(&optimised_) || !LoadAdjustmentRow(&r, &adjustment_row_) || !r.Pod(&line_scan_velocity_) ||
      !r.Pod(&measured_velocity_) || !r.Bool(&jets) || !r.Pod(&jets_built_at_)) {
    return r.error();
  }
  // The arrangement's derived parts, as the run built them: bar config, capture, layout,
  // predictors and a fresh tracker (line_scan_velocity_ is already the run's).
  if (EngineError e = Arrange(arrangement_); !e.ok()) {
    r.Fail("the state's arrangement is refused: " + e.message);
    return r.error();
  }
  if (jets) {
    BuildJets();
    world_.AddForcing(&drag_);
  }
  if (EngineError e = valves_.LoadState(&r); !e.ok()) return e;
  bool has_tracker = false;
  if (!r.Bool(&has_tracker)) return r.error();
  if (has_tracker != (tracker_ != nullptr)) {
    r.Fail("the state's tracker does not match the config's sorting model");
    return r.error();
  }
  if (tracker_) {
    if (EngineError e = tracker_->LoadState(&r); !e.ok()) return e;
  }
  int64_t gate_misses_at_warmup = 0, tracks_started_at_warmup = 0;
  bool has_shadow = false;
  if (!r.Rng(&shadow_rng_) || !r.Pod(&gate_misses_at_warmup) || !r.Pod(&tracks_started_at_warmup) ||
      !r.Bool(&has_shadow)) {
    return r.error();
  }
  gate_misses_at_warmup_ = gate_misses_at_warmup;
  tracks_started_at_warmup_ = tracks_started_at_warmup;
  if (has_shadow != (shadow_ != nullptr)) {
    r.Fail("the state's shadow predictions do not match the config's shadow_predictions");
    return r.error();
  }
  if (shadow_ && !shadow_->LoadState(&r)) return r.error();

  const int shape_count = static_cast<int>(shapes_.shapes.size());
  if (!r.Section("sorting_run.particles") ||
      !r.Vector(
          &info_,
          [shape_count](StateReader& in, ParticleInfo* p) {
            int32_t shape = 0, commands = 0, fate = 0;
            if (!in.Pod(&shape) || !in.Bool(&p->reject) || !in.Bool(&p->classified_reject) || !in.Bool(&p->detected) ||
                !in.Bool(&p->predicted) || !in.Bool(&p->line_seen) || !in.Pod(&commands) || !in.Bool(&p->has_fate) ||
                !in.Pod(&p->edge_velocity) || !in.Pod(&fate) || !in.Bool(&p->cleared_edge) || !in.Dense(&p->previous)) {
              return false;
            }
            // -1: an id the run never saw (clump ids have no gaps in a sorting run, but
            // the state does not rely on it).
            if (shape < -1 || shape >= shape_count || fate < 0 || fate >= kFateCount) {
              return in.Fail("a particle record holds shape " + std::to_string(shape) + ", fate " + std::to_string(fate));
            }
            p->shape = shape;
            p->commands = commands;
            p->fate = static_cast<Fate>(fate);
            return true;
          },
          8) ||
      !r.Vector(
          &flight_starts_,
          [shape_count](StateReader& in, FlightStart* f) {
            int32_t shape = 0, fate = 0;
            if (!in.Pod(&f->id) || !in.Pod(&shape) || !in.Pod(&f->time) || !in.Dense(&f->position) ||
                !in.Dense(&f->velocity) || !in.Dense(&f->orientation.coeffs()) || !in.Dense(&f->body_rate) ||
                !in.Pod(&fate)) {
              return false;
            }
            if (shape < 0 || shape >= shape_count || fate < 0 || fate >= kFateCount) {
              return in.Fail("a flight start holds shape " + std::to_string(shape));
            }
            f->shape = shape;
            f->run_fate = static_cast<Fate>(fate);
            return true;
          },
          8) ||
      !r.Size(&removed_seen_)) {
    return r.error();
  }
  if (EngineError e = fates_.LoadState(&r); !e.ok()) return e;
  int64_t commands_before_warmup = 0, coupled = 0;
  if (!r.Vector(
          &fate_rows_,
          [](StateReader& in, ParticleFateRow* f) {
            int32_t commands = 0;
            if (!in.Pod(&f->particle) || !in.String(&f->material) || !in.Bool(&f->reject) || !in.Bool(&f->detected) ||
                !in.Bool(&f->classified_reject) || !in.Pod(&commands) || !in.String(&f->fate) || !in.Pod(&f->time) ||
                !in.Pod(&f->mass) || !in.Pod(&f->edge_velocity)) {
              return false;
            }
            f->commands = commands;
            return true;
          },
          8) ||
      !r.PodVector(&warmup_velocity_sum_) || !r.PodVector(&warmup_velocity_count_) ||
      !r.Pod(&commands_before_warmup) || !r.Bool(&counting_) || !r.Pod(&coupled)) {
    return r.error();
  }
  commands_before_warmup_ = commands_before_warmup;
  drag_.set_coupled_clump_steps(coupled);
  if (warmup_velocity_sum_.size() != c_.materials.size() || warmup_velocity_count_.size() != c_.materials.size()) {
    r.Fail("the warm-up sums do not match the materials");
    return r.error();
  }
  // Every clump in the world and every flight start is a particle the run knows.
  const dem::DemState& s = world_.state();
  if ((s.size() > 0 && s.id.back() >= info_.size()) || removed_seen_ > world_.removed().size()) {
    r.Fail("the particle records do not cover the DEM world's clumps");
    return r.error();
  }
  for (const FlightStart& f : flight_starts_) {
    if (f.id >= info_.size()) {
      r.Fail("a flight start names an unknown particle");
      return r.error();
    }
  }
  for (const FateRecord& f : fates_.records()) {
    if (f.particle >= info_.size()) {
      r.Fail("a fate names an unknown particle");
      return r.error();
    }
  }

  if (!r.Section("sorting_run.outputs") ||
      !r.Vector(
          &partial->rate_series,
          [](StateReader& in, RateSampleRow* row) {
            int64_t reject = 0, accept = 0, activations = 0;
            if (!in.Pod(&row->time) || !in.Pod(&reject) || !in.Pod(&accept)) return false;
            for (double* v : {&row->tnr, &row->tnr_lo, &row->tnr_hi, &row->tpr, &row->tpr_lo, &row->tpr_hi}) {
              if (!in.Pod(v)) return false;
            }
            if (!in.Pod(&activations)) return false;
            row->reject_with_fate = reject;
            row->accept_with_fate = accept;
            row->activations = activations;
            return true;
          },
          10 * sizeof(double)) ||
      !LoadAdjustmentRow(&r, &partial->adjustment_row) || !r.Section("sorting_run.end")) {
    return r.error();
  }
  if (EngineError e = r.Finish(); !e.ok()) return e;
  *step = h.step;
  return EngineError::Ok();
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
  if (shadow_) {
    long long gate_misses = 0, tracks_started = 0;
    if (tracker_) {
      // Tracks still alive at the end count as ended here.
      std::vector<EndedTrack> alive;
      for (const Track& k : tracker_->tracks()) alive.push_back({k.id(), k.TruthIds()});
      if (counting_) shadow_->NoteEndedTracks(alive);
      gate_misses = tracker_->counters().gate_misses - gate_misses_at_warmup_;
      tracks_started = tracker_->counters().started - tracks_started_at_warmup_;
    }
    shadow_->Finish(0.5 * c_.nozzle_pitch, gate_misses, tracks_started, &out->predictions, &out->prediction_summary);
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
  // This attempt's rate: a resumed run times only the steps it ran itself.
  const long long timed_sphere_steps = prof.sphere_steps - sphere_steps_at_start_;
  m.sphere_steps_per_second = wall_seconds > 0.0 ? static_cast<double>(timed_sphere_steps) / wall_seconds : 0.0;
  m.peak_clumps = prof.peak_clumps;
  m.peak_spheres = prof.peak_spheres;
  m.neighbour_rebuilds = world_.neighbour_rebuilds();
  m.dem_kernel = dem::StepKernelName(world_.kernel());
  out->threads = c_.threads;
  // The step profile: the world's stages (its control stage split into the sorter's),
  // the optimisation, and what is left of the wall time.
  out->step_profile.clear();
  const long long timed_steps = std::max(1LL, prof.steps - steps_at_start_);  // this attempt's
  double accounted = 0.0;
  auto add = [&](std::string name, double seconds, bool per_step) {
    accounted += seconds;
    out->step_profile.push_back({std::move(name), seconds, wall_seconds > 0.0 ? seconds / wall_seconds : kNaN,
                                 per_step ? 1e6 * seconds / static_cast<double>(timed_steps) : kNaN});
  };
  for (size_t k = 0; k < static_cast<size_t>(dem::Stage::kControl); ++k) {
    add(dem::StageName(static_cast<dem::Stage>(k)), prof.seconds[k], true);
  }
  for (size_t k = 0; k < sorter_seconds_.size(); ++k) add(kSorterStageNames[k], sorter_seconds_[k], true);
  // The control stage's own overhead (its timer, the call) beyond the sorter's stages.
  double sorter = 0.0;
  for (double v : sorter_seconds_) sorter += v;
  add("control.other", std::max(0.0, prof.seconds[static_cast<size_t>(dem::Stage::kControl)] - sorter), true);
  add("optimise", optimise_seconds_, false);
  add("other", std::max(0.0, wall_seconds - accounted), false);
}

}  // namespace

namespace {

// RunSorting and ResumeSorting: `resume` null for a fresh run. *state_refused is set when
// LoadState refused the bytes (nothing ran).
EngineError RunOrResume(const SortingRunConfig& config, RunObserver& observer, SortingRunResult* out,
                        dem::SnapshotSink* snapshots, double snapshot_interval, const std::string* resume,
                        bool* state_refused) {
  if (EngineError e = ValidateSortingRun(config); !e.ok()) return e;
  if (snapshot_interval > 0.0 && snapshots == nullptr) {
    return EngineError::Invalid("sorting.snapshot_interval: set, but nobody receives the snapshots");
  }
  const SortingShapes shapes = BuildSortingShapes(config);
  dem::DemModel model;
  if (EngineError e = BuildSortingModel(config, shapes, &model); !e.ok()) return e;
  SortingRunResult result;
  SortingRunner runner(config, shapes, model);
  if (EngineError e = runner.Run(observer, snapshots, snapshot_interval, resume, &result); !e.ok()) {
    if (state_refused != nullptr && resume != nullptr && e.kind == EngineErrorKind::kInvalidConfig &&
        e.message.rfind("state: ", 0) == 0) {
      *state_refused = true;
    }
    return e;
  }
  result.warnings = FeedOccupancyWarnings(config, shapes);
  *out = std::move(result);
  return EngineError::Ok();
}

}  // namespace

EngineError RunSorting(const SortingRunConfig& config, RunObserver& observer, SortingRunResult* out,
                       dem::SnapshotSink* snapshots, double snapshot_interval) {
  return RunOrResume(config, observer, out, snapshots, snapshot_interval, nullptr, nullptr);
}

EngineError ResumeSorting(const SortingRunConfig& config, const std::string& state, RunObserver& observer,
                          SortingRunResult* out, bool* state_refused) {
  if (state_refused != nullptr) *state_refused = false;
  StateReader r;
  StateHeader h;
  EngineError e = StateReader::Open(state, kSortingStateKind, &r);
  if (e.ok()) e = ReadStateHeader(&r, &h);
  if (!e.ok()) {
    if (state_refused != nullptr) *state_refused = true;
    return e;
  }
  // The run continues with the thread counts it started with.
  SortingRunConfig c = config;
  c.threads = h.threads;
  c.adjustment.threads = h.adjustment_threads;
  return RunOrResume(c, observer, out, nullptr, 0.0, &state, state_refused);
}

EngineError InspectSortingState(const std::string& state, SortingStateInfo* out) {
  StateReader r;
  if (EngineError e = StateReader::Open(state, kSortingStateKind, &r); !e.ok()) return e;
  StateHeader h;
  if (EngineError e = ReadStateHeader(&r, &h); !e.ok()) return e;
  out->engine_version = h.engine_version;
  out->step = h.step;
  out->step_count = h.step_count;
  out->simulated_time = h.time;
  out->threads = h.threads;
  out->adjustment_threads = h.adjustment_threads;
  return EngineError::Ok();
}

}  // namespace sorter::engine::sorting
