// Checkpoint and resume of the sorting run (docs/checkpoints.md): a run checkpointed at
// step k and resumed in a fresh runner gives the uninterrupted run's result bit for bit,
// for k during the warm-up (before and after the jets exist), at the optimiser's step,
// after the first valve command and near the end; taking checkpoints changes nothing; a
// resumed run's own checkpoints are byte-identical to the uninterrupted run's at the same
// step (which catches state the writer forgot, even where it does not change this run's
// results); and damaged or foreign states are refused before anything runs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <set>

#include "engine/sorting/run/sorting_run.h"
#include "tests/engine/sorting/run/sorting_test_config.h"

namespace sorter::engine::sorting {
namespace {

// Checkpoints after the steps in `at` (the run polls once after every step but the last,
// so the n-th poll follows step first + n).
class CheckpointAt : public RunObserver {
 public:
  CheckpointAt(std::set<long long> at, long long first) : at_(std::move(at)), next_(first) {}
  bool ShouldCheckpoint() override {
    last_ = next_++;
    return at_.count(last_) > 0;
  }
  void OnCheckpoint(const std::string& bytes, double t) override {
    states[last_] = bytes;
    times[last_] = t;
  }
  long long polls_after() const { return last_; }
  std::map<long long, std::string> states;
  std::map<long long, double> times;

 private:
  std::set<long long> at_;
  long long next_;
  long long last_ = 0;
};

// The tracking model with lagged valves, position noise and misclassification (every
// random draw of the run), the arrangement optimised after the warm-up, the error budget's
// recheck: the run with the most state. Two threads, a narrow belt, 0.8 s.
SortingRunConfig Tracking() {
  SortingRunConfig c = testing::TestSortingConfig(1.5, 0.5);
  c.geometry.belt_width = 0.04;
  // The chute close to the edge and the feed just above it (as scenarios/small_sorting.json):
  // particles reach the edge, and valves fire, well within the warm-up.
  c.geometry.chute_lower_edge_x = -0.15;
  c.feed_box = geometry::Aabb{Eigen::Vector3d(-0.26, 0.005, 0.14), Eigen::Vector3d(-0.19, 0.035, 0.22)};
  c.mass_flow = 0.03;
  c.duration = 0.8;
  c.warmup = 0.5;
  c.model = SortingModelKind::kTracking;
  c.valves.mode = ValveMode::kLagged;
  c.detection.position_noise = 2e-4;
  c.detection.misclassification = 0.05;
  c.adjustment.ga.population = 40;
  c.adjustment.ga.max_generations = 12;
  c.recheck_sample = 8;
  c.seed = 11;
  c.threads = 2;
  c.adjustment.threads = 2;
  return c;
}

// The line-scan model, instantaneous valves, an explicit arrangement, a rate target.
SortingRunConfig LineScan() {
  SortingRunConfig c = Tracking();
  c.model = SortingModelKind::kLineScan;
  c.valves.mode = ValveMode::kInstantaneous;
  c.detection.position_noise = 0.0;
  c.arrangement_source = ArrangementSource::kExplicit;
  c.threads = 1;
  c.adjustment.threads = 1;
  c.seed = 5;
  return c;
}

uint64_t Bits(double v) {
  uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

#define EXPECT_SAME(a, b) EXPECT_EQ(Bits(a), Bits(b)) << #a << ": " << (a) << " vs " << (b)

void ExpectSameArrangement(const SortingArrangement& a, const SortingArrangement& b) {
  EXPECT_SAME(a.nozzle.x, b.nozzle.x);
  EXPECT_SAME(a.nozzle.z, b.nozzle.z);
  EXPECT_SAME(a.nozzle.jet_angle_deg, b.nozzle.jet_angle_deg);
  EXPECT_SAME(a.reject.x, b.reject.x);
  EXPECT_SAME(a.reject.z, b.reject.z);
  EXPECT_SAME(a.reject.opening_angle_deg, b.reject.opening_angle_deg);
  EXPECT_SAME(a.reject.opening_length, b.reject.opening_length);
  EXPECT_SAME(a.reject.depth, b.reject.depth);
  EXPECT_SAME(a.accept.z, b.accept.z);
  EXPECT_SAME(a.accept.opening_width, b.accept.opening_width);
  EXPECT_SAME(a.accept.depth, b.accept.depth);
  EXPECT_SAME(a.accept_x, b.accept_x);
  EXPECT_SAME(a.activation_x, b.activation_x);
  EXPECT_SAME(a.activation_duration, b.activation_duration);
}

// Every output bit for bit, except the wall-clock fields (which time the attempt).
void ExpectSameResult(const SortingRunResult& a, const SortingRunResult& b) {
  const SortingSummary &s = a.summary, &t = b.summary;
  EXPECT_SAME(s.belt_velocity, t.belt_velocity);
  EXPECT_SAME(s.mass_flow, t.mass_flow);
  EXPECT_EQ(s.model, t.model);
  EXPECT_EQ(s.valve_mode, t.valve_mode);
  EXPECT_SAME(s.measured_particle_velocity, t.measured_particle_velocity);
  EXPECT_SAME(s.line_scan_velocity, t.line_scan_velocity);
  ExpectSameArrangement(s.arrangement, t.arrangement);
  EXPECT_EQ(s.arrangement_optimised, t.arrangement_optimised);
  EXPECT_EQ(s.inserted, t.inserted);
  EXPECT_EQ(s.activations, t.activations);
  EXPECT_EQ(s.narrowed, t.narrowed);
  EXPECT_EQ(s.blocked, t.blocked);
  EXPECT_EQ(s.merged, t.merged);
  EXPECT_SAME(s.narrowed_share, t.narrowed_share);
  EXPECT_EQ(s.tracks_started, t.tracks_started);
  EXPECT_EQ(s.tracks_dropped, t.tracks_dropped);
  EXPECT_SAME(s.simulated_time, t.simulated_time);
  EXPECT_EQ(s.stopped_at_target, t.stopped_at_target);
  EXPECT_EQ(s.steps, t.steps);
  EXPECT_EQ(s.sphere_steps, t.sphere_steps);
  EXPECT_EQ(s.subsystems.feed_inlet, t.subsystems.feed_inlet);
  EXPECT_EQ(s.subsystems.tracker, t.subsystems.tracker);
  EXPECT_EQ(s.subsystems.jets, t.subsystems.jets);
  EXPECT_SAME(s.subsystems.jets_built_at, t.subsystems.jets_built_at);
  EXPECT_EQ(s.subsystems.coupled_clump_steps, t.subsystems.coupled_clump_steps);

  // Shadow predictions (their recorder is part of the state).
  ASSERT_EQ(a.predictions.size(), b.predictions.size());
  for (size_t k = 0; k < a.predictions.size(); ++k) {
    EXPECT_EQ(a.predictions[k].particle, b.predictions[k].particle);
    EXPECT_EQ(a.predictions[k].model, b.predictions[k].model);
    EXPECT_SAME(a.predictions[k].predicted_time, b.predictions[k].predicted_time);
    EXPECT_SAME(a.predictions[k].true_time, b.predictions[k].true_time);
    EXPECT_SAME(a.predictions[k].y_error, b.predictions[k].y_error);
  }
  ASSERT_EQ(a.prediction_summary.size(), b.prediction_summary.size());
  for (size_t k = 0; k < a.prediction_summary.size(); ++k) {
    EXPECT_SAME(a.prediction_summary[k].rms_time_error_ms, b.prediction_summary[k].rms_time_error_ms);
    EXPECT_EQ(a.prediction_summary[k].gate_misses, b.prediction_summary[k].gate_misses);
    EXPECT_EQ(a.prediction_summary[k].fragmented_particles, b.prediction_summary[k].fragmented_particles);
    EXPECT_EQ(a.prediction_summary[k].tracks_started, b.prediction_summary[k].tracks_started);
  }

  ASSERT_EQ(a.rates.size(), b.rates.size());
  for (size_t k = 0; k < a.rates.size(); ++k) {
    const RateRow &x = a.rates[k], &y = b.rates[k];
    EXPECT_EQ(x.particle_class, y.particle_class);
    EXPECT_EQ(x.with_fate, y.with_fate);
    EXPECT_EQ(x.correct, y.correct);
    EXPECT_EQ(x.wrong, y.wrong);
    EXPECT_EQ(x.lost, y.lost);
    EXPECT_EQ(x.in_flight, y.in_flight);
    for (auto [u, v] : {std::pair{x.rate, y.rate}, {x.rate_lo, y.rate_lo}, {x.rate_hi, y.rate_hi},
                        {x.wrong_share, y.wrong_share}, {x.lost_share, y.lost_share},
                        {x.mass_recovery, y.mass_recovery}, {x.purity, y.purity}}) {
      EXPECT_SAME(u, v);
    }
  }
  ASSERT_EQ(a.rate_series.size(), b.rate_series.size());
  for (size_t k = 0; k < a.rate_series.size(); ++k) {
    const RateSampleRow &x = a.rate_series[k], &y = b.rate_series[k];
    EXPECT_EQ(x.reject_with_fate, y.reject_with_fate) << "sample " << k;
    EXPECT_EQ(x.accept_with_fate, y.accept_with_fate) << "sample " << k;
    EXPECT_EQ(x.activations, y.activations) << "sample " << k;
    for (auto [u, v] : {std::pair{x.time, y.time}, {x.tnr, y.tnr}, {x.tnr_lo, y.tnr_lo}, {x.tnr_hi, y.tnr_hi},
                        {x.tpr, y.tpr}, {x.tpr_lo, y.tpr_lo}, {x.tpr_hi, y.tpr_hi}}) {
      EXPECT_SAME(u, v);
    }
  }
  ASSERT_EQ(a.nozzle_log.size(), b.nozzle_log.size());
  for (size_t k = 0; k < a.nozzle_log.size(); ++k) {
    const NozzleLogRow &x = a.nozzle_log[k], &y = b.nozzle_log[k];
    EXPECT_EQ(x.nozzle, y.nozzle) << "row " << k;
    EXPECT_EQ(x.particle, y.particle) << "row " << k;
    EXPECT_EQ(x.narrowed, y.narrowed) << "row " << k;
    EXPECT_EQ(x.blocked, y.blocked) << "row " << k;
    EXPECT_EQ(x.merged, y.merged) << "row " << k;
    for (auto [u, v] : {std::pair{x.issued_at, y.issued_at}, {x.requested_start, y.requested_start},
                        {x.requested_end, y.requested_end}, {x.effective_start, y.effective_start},
                        {x.effective_end, y.effective_end}}) {
      EXPECT_SAME(u, v);
    }
  }
  ASSERT_EQ(a.fates.size(), b.fates.size());
  for (size_t k = 0; k < a.fates.size(); ++k) {
    const ParticleFateRow &x = a.fates[k], &y = b.fates[k];
    EXPECT_EQ(x.particle, y.particle) << "fate " << k;
    EXPECT_EQ(x.material, y.material) << "fate " << k;
    EXPECT_EQ(x.reject, y.reject) << "fate " << k;
    EXPECT_EQ(x.detected, y.detected) << "fate " << k;
    EXPECT_EQ(x.classified_reject, y.classified_reject) << "fate " << k;
    EXPECT_EQ(x.commands, y.commands) << "fate " << k;
    EXPECT_EQ(x.fate, y.fate) << "fate " << k;
    EXPECT_SAME(x.time, y.time);
    EXPECT_SAME(x.mass, y.mass);
    EXPECT_SAME(x.edge_velocity, y.edge_velocity);
  }
  const AdjustmentRow &p = a.adjustment_row, &q = b.adjustment_row;
  EXPECT_EQ(p.material, q.material);
  for (auto [u, v] :
       {std::pair{p.belt_velocity, q.belt_velocity}, {p.particle_velocity, q.particle_velocity},
        {p.alpha_deg, q.alpha_deg}, {p.beta_deg, q.beta_deg}, {p.x_c, q.x_c}, {p.x_n, q.x_n},
        {p.activation_duration, q.activation_duration}, {p.activation_offset, q.activation_offset},
        {p.activation_x, q.activation_x}, {p.accept_x, q.accept_x}, {p.objective_geometry, q.objective_geometry},
        {p.objective_timing, q.objective_timing}}) {
    EXPECT_SAME(u, v);
  }
  EXPECT_EQ(p.evaluations, q.evaluations);
  const SortingErrorBudget &e = a.error_budget, &f = b.error_budget;
  EXPECT_EQ(e.sampled, f.sampled);
  EXPECT_EQ(e.fate_changes, f.fate_changes);
  EXPECT_EQ(e.interaction_changes, f.interaction_changes);
  for (auto [u, v] : {std::pair{e.fate_change_share, f.fate_change_share}, {e.fate_change_lo, f.fate_change_lo},
                      {e.fate_change_hi, f.fate_change_hi}, {e.mean_crossing_shift, f.mean_crossing_shift},
                      {e.max_crossing_shift, f.max_crossing_shift}}) {
    EXPECT_SAME(u, v);
  }
  EXPECT_EQ(a.threads, b.threads);
  EXPECT_EQ(a.warnings, b.warnings);
}

SortingRunResult RunFresh(const SortingRunConfig& c, RunObserver& observer) {
  SortingRunResult r;
  const EngineError e = RunSorting(c, observer, &r);
  EXPECT_TRUE(e.ok()) << e.message;
  return r;
}

SortingRunResult Resume(const SortingRunConfig& c, const std::string& state, RunObserver& observer) {
  SortingRunResult r;
  bool refused = true;
  const EngineError e = ResumeSorting(c, state, observer, &r, &refused);
  EXPECT_TRUE(e.ok()) << e.message;
  EXPECT_FALSE(refused);
  return r;
}

// Where two states first differ: the byte offset and the section it lies in (the last
// section tag before it), for a failure message that names the state that was missed.
std::string FirstDifference(const std::string& a, const std::string& b) {
  size_t at = 0;
  while (at < a.size() && at < b.size() && a[at] == b[at]) ++at;
  if (at == a.size() && at == b.size()) return "none";
  std::string section = "header";
  size_t best = 0;
  for (const char* tag : {"dem_world", "dem_world.clumps", "dem_world.counters", "dem_world.neighbours",
                          "dem_world.history", "dem_world.end", "feed_inlet", "sorting_run.runner", "valve_bank",
                          "tracker", "sorting_run.particles", "fate_counter", "sorting_run.outputs", "sorting_run.end"}) {
    const std::string t = std::string(tag);
    for (size_t p = a.find(t); p != std::string::npos && p < at; p = a.find(t, p + 1)) {
      if (p >= best) {
        best = p;
        section = t;
      }
    }
  }
  return "byte " + std::to_string(at) + " of " + std::to_string(a.size()) + ", " +
         std::to_string(at - best) + " bytes into section '" + section + "'";
}

long long StepOf(const SortingRunConfig& c, double t) { return static_cast<long long>(std::ceil(t / c.dem.time_step)); }

// The whole check for one config: the uninterrupted run, the same run checkpointed at
// `ks` (results unchanged), each checkpoint resumed (results unchanged), and each resumed
// run checkpointing again at the next k (bytes unchanged).
void CheckResume(const SortingRunConfig& c, std::set<long long> ks) {
  const long long steps = std::llround(c.duration / c.dem.time_step);
  SortingRunResult plain;
  {
    CheckpointAt none({}, 1);
    plain = RunFresh(c, none);
    EXPECT_EQ(none.polls_after(), steps - 1) << "one poll after every step but the last";
  }
  CheckpointAt taking(ks, 1);
  const SortingRunResult checkpointed = RunFresh(c, taking);
  SCOPED_TRACE("checkpointing run against the plain run");
  ExpectSameResult(plain, checkpointed);
  ASSERT_EQ(taking.states.size(), ks.size());

  for (auto it = ks.begin(); it != ks.end(); ++it) {
    const long long k = *it;
    SCOPED_TRACE("resumed after step " + std::to_string(k));
    const std::string& state = taking.states.at(k);
    SortingStateInfo info;
    ASSERT_TRUE(InspectSortingState(state, &info).ok());
    EXPECT_EQ(info.step, k);
    EXPECT_EQ(info.step_count, steps);
    EXPECT_EQ(info.threads, c.threads);
    EXPECT_EQ(Bits(info.simulated_time), Bits(taking.times.at(k)));
    const auto next = std::next(it);
    std::set<long long> again;
    if (next != ks.end()) again.insert(*next);
    CheckpointAt resumed_observer(again, k + 1);
    const SortingRunResult resumed = Resume(c, state, resumed_observer);
    ExpectSameResult(plain, resumed);
    EXPECT_EQ(resumed_observer.polls_after(), steps - 1);
    if (next != ks.end()) {
      ASSERT_EQ(resumed_observer.states.count(*next), 1u);
      EXPECT_TRUE(resumed_observer.states.at(*next) == taking.states.at(*next))
          << "the resumed run's checkpoint after step " << *next << " differs from the uninterrupted run's: "
          << FirstDifference(taking.states.at(*next), resumed_observer.states.at(*next));
    }
  }
}

TEST(SortingResume, TrackingRunResumedAnywhereEqualsTheUninterruptedRun) {
  const SortingRunConfig c = Tracking();
  // Where things happen, from a run without checkpoints: the first valve command (which
  // also builds the jets) and the warm-up's end (the optimiser).
  CheckpointAt none({}, 1);
  const SortingRunResult plain = RunFresh(c, none);
  ASSERT_GT(plain.fates.size(), 10u);
  ASSERT_GT(plain.nozzle_log.size(), 5u);
  ASSERT_TRUE(plain.summary.subsystems.jets);
  ASSERT_GT(plain.summary.tracks_started, 0);
  ASSERT_GT(plain.error_budget.sampled, 0);
  const long long warmup = StepOf(c, c.warmup);
  const long long first_command = StepOf(c, plain.nozzle_log.front().issued_at);
  const long long jets = StepOf(c, plain.summary.subsystems.jets_built_at);
  const long long steps = std::llround(c.duration / c.dem.time_step);
  ASSERT_LT(first_command + 200, steps);
  ASSERT_LT(first_command + 37, warmup) << "valves fire during the warm-up, so one checkpoint falls after the first "
                                           "command but before the optimiser";
  const std::set<long long> ks = {1,                          // the first step: feed, no particle on the belt
                                  std::min(jets, warmup) / 2,  // warm-up, no jets yet
                                  first_command + 37,          // warm-up, after the first valve command
                                  warmup,                      // the optimiser's step
                                  warmup + 401,                // counting, after the first rate samples
                                  steps - 2};                  // one step before the last
  CheckResume(c, ks);
}

TEST(SortingResume, LineScanRunWithExplicitArrangement) {
  const SortingRunConfig c = LineScan();
  const long long steps = std::llround(c.duration / c.dem.time_step);
  CheckResume(c, {steps / 3, StepOf(c, c.warmup) + 1, steps - 100});
}

TEST(SortingResume, ResumedRunKeepsItsThreadCount) {
  // The worker that resumes may be configured with other threads; the state decides.
  SortingRunConfig c = Tracking();
  c.duration = 0.7;
  const long long k = 6000;
  CheckpointAt taking({k}, 1);
  const SortingRunResult plain = RunFresh(c, taking);
  SortingRunConfig other = c;
  other.threads = 1;
  other.adjustment.threads = 1;
  CheckpointAt none({}, k + 1);
  const SortingRunResult resumed = Resume(other, taking.states.at(k), none);
  ExpectSameResult(plain, resumed);
  EXPECT_EQ(resumed.threads, 2);
}

TEST(SortingResume, DamagedOrForeignStatesAreRefusedBeforeAnythingRuns) {
  SortingRunConfig c = Tracking();
  c.duration = 0.7;
  const long long k = 3000;
  CheckpointAt taking({k}, 1);
  (void)RunFresh(c, taking);
  const std::string good = taking.states.at(k);

  auto refused = [](const SortingRunConfig& config, const std::string& state, const std::string& expect) {
    SCOPED_TRACE(expect);
    CheckpointAt none({}, 1);
    SortingRunResult r;
    bool was_refused = false;
    const EngineError e = ResumeSorting(config, state, none, &r, &was_refused);
    EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig) << e.message;
    EXPECT_TRUE(was_refused) << e.message;
    EXPECT_NE(e.message.find(expect), std::string::npos) << e.message;
    EXPECT_EQ(none.polls_after(), 0) << "nothing ran";
  };
  std::string flipped = good;
  flipped[flipped.size() / 2] ^= 0x10;
  refused(c, flipped, "checksum");
  refused(c, good.substr(0, good.size() - 100), "checksum");
  refused(c, "not a state at all", "SRTSTATE");
  SortingRunConfig other_seed = c;
  other_seed.seed = c.seed + 1;
  refused(other_seed, good, "another configuration");
  SortingRunConfig shorter = c;
  shorter.duration = 0.65;
  refused(shorter, good, "another configuration");
  // The DEM settings the fingerprint once left out: the pair table and the contact models.
  SortingRunConfig other_pairs = c;
  const MaterialPairEntry first = other_pairs.dem.pairs.entries().at(0);
  other_pairs.dem.pairs.Set(first.a, first.b, {first.values.restitution, first.values.sliding_friction + 0.1,
                                               first.values.rolling_friction});
  refused(other_pairs, good, "another configuration");
  SortingRunConfig other_rolling = c;
  other_rolling.dem.contact_models.rolling = "elastic_plastic";
  refused(other_rolling, good, "another configuration");

  SortingStateInfo info;
  ASSERT_TRUE(InspectSortingState(good, &info).ok());
  EXPECT_EQ(info.step, k);
  EXPECT_GT(info.simulated_time, 0.0);
}

}  // namespace
}  // namespace sorter::engine::sorting
