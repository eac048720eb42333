#include "engine/dem/transport/transport_study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <functional>

#include "engine/dem/transport/clump_shapes.h"
#include "engine/dem/transport/edge_statistics.h"
#include "engine/dem/transport/feed_inlet.h"
#include "engine/dem/transport/occupancy_raster.h"
#include "engine/dem/transport/transport_state.h"
#include "engine/dem/world/dem_world.h"
#include "engine/core/format.h"

namespace sorter::engine::dem {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kBeltCode = "CB";  // seed Tab. 1: conveyor belt
constexpr const char* kWallCode = "SW";  // seed Tab. 1: sorter wall

// The engine's own guard: the service validates first, but sorter-sim and tests call the
// engine directly, and nothing may run on values that make no sense.
EngineError Validate(const TransportStudyConfig& c) {
  if (c.belt_velocities.empty()) return EngineError::Invalid("transport.belt_velocities: at least one is required");
  for (double v : c.belt_velocities) {
    if (!(v > 0.0 && v <= 10.0)) return EngineError::Invalid(Format("transport.belt_velocities: %g m/s is outside (0, 10]", v));
  }
  if (c.mass_flows.empty()) return EngineError::Invalid("transport.mass_flows: at least one is required");
  for (double q : c.mass_flows) {
    if (!(q > 0.0 && q <= 5.0)) return EngineError::Invalid(Format("transport.mass_flows: %g kg/s is outside (0, 5]", q));
  }
  if (c.materials.empty()) return EngineError::Invalid("transport.feed: at least one material is required");
  double fractions = 0.0;
  for (const TransportMaterial& m : c.materials) {
    if (!(m.mass_fraction > 0.0 && m.mass_fraction <= 1.0))
      return EngineError::Invalid("transport.feed[" + m.name + "].mass_fraction: must be in (0, 1]");
    fractions += m.mass_fraction;
    if (m.library.templates.empty())
      return EngineError::Invalid("transport.feed[" + m.name + "]: its clump library has no templates");
    if (const std::string e = ValidateClumpLibrary(m.library); !e.empty())
      return EngineError::Invalid("transport.feed[" + m.name + "].clump_library: " + e);
    if (!(m.library.density > 0.0)) return EngineError::Invalid("transport.feed[" + m.name + "]: density must be > 0");
  }
  if (std::abs(fractions - 1.0) > 1e-6)
    return EngineError::Invalid(Format("transport.feed: mass fractions must sum to 1, got %.9g", fractions));
  if (!(c.duration > 0.0)) return EngineError::Invalid("transport.duration: must be > 0");
  if (!(c.warmup >= 0.0 && c.warmup < c.duration))
    return EngineError::Invalid(Format("transport.warmup: must be in [0, duration (%g s)), got %g", c.duration, c.warmup));
  if (!(c.sample_interval >= c.dem.time_step && c.sample_interval <= c.duration))
    return EngineError::Invalid("transport.sample_interval: must be in [time_step, duration]");
  if (c.histogram_bins < 1 || !(c.histogram_max_velocity > 0.0))
    return EngineError::Invalid("transport.histogram: bins >= 1 and max velocity > 0 required");
  if (!(c.occupancy_cell > 0.0) || !(c.occupancy_window_length > 0.0))
    return EngineError::Invalid("transport.occupancy: window length and cell must be > 0");
  if (c.feed_box.empty() || !(c.feed_box.min.array() < c.feed_box.max.array()).all())
    return EngineError::Invalid("transport.feed_box: min must be below max on every axis");
  if (c.snapshot_interval > 0.0 && c.snapshots == nullptr)
    return EngineError::Invalid("transport.snapshot_interval: set, but nobody receives the snapshots");
  return EngineError::Ok();
}

// The parts of the model every point shares; the walls differ by belt velocity only.
struct SharedModel {
  std::vector<std::string> codes;      // DemModelConfig::materials
  std::vector<ClumpShape> shapes;
  std::vector<int> material_of_shape;  // transport material index
  std::vector<double> mass_of_shape;
  std::vector<FeedComponent> components;
};

SharedModel BuildShared(const TransportStudyConfig& c) {
  SharedModel s;
  for (const TransportMaterial& m : c.materials) {
    if (std::find(s.codes.begin(), s.codes.end(), m.pair_code) == s.codes.end()) s.codes.push_back(m.pair_code);
  }
  s.codes.push_back(kBeltCode);
  s.codes.push_back(kWallCode);
  for (size_t mi = 0; mi < c.materials.size(); ++mi) {
    const TransportMaterial& m = c.materials[mi];
    const int code = static_cast<int>(std::find(s.codes.begin(), s.codes.end(), m.pair_code) - s.codes.begin());
    FeedComponent component;
    component.mass_fraction = m.mass_fraction;
    for (const ClumpTemplate& t : m.library.templates) {
      component.shapes.push_back(static_cast<int>(s.shapes.size()));
      s.shapes.push_back(ShapeFromTemplate(t, m.library.density, code));
      s.material_of_shape.push_back(static_cast<int>(mi));
      s.mass_of_shape.push_back(s.shapes.back().mass);
    }
    s.components.push_back(std::move(component));
  }
  return s;
}

EngineError BuildModel(const TransportStudyConfig& c, const SharedModel& shared, double belt_velocity, DemModel* out) {
  DemModelConfig m;
  m.materials = shared.codes;
  m.shapes = shared.shapes;
  geometry::SorterSceneGeometryConfig g = c.geometry;
  g.belt_velocity = belt_velocity;
  g.belt_material = kBeltCode;
  g.wall_material = kWallCode;
  if (geometry::Status s = geometry::BuildSorterSceneGeometry(g, &m.walls); !s.ok()) {
    return EngineError::Invalid("sorter geometry: " + s.message);
  }
  ApplyDemSettings(c.dem, Eigen::Vector3d(0.0, 0.0, -c.gravity), &m);
  // Clumps are removed once past the edge (their flight is the sorting run's business),
  // and when they fall off the belt or leave the scene (lost).
  const double x_end = std::max(c.edge_x, 0.0) + 0.02;
  m.domain.min = Eigen::Vector3d(std::min(-g.belt_length, c.feed_box.min.x()) - 0.05, -0.02, -0.05);
  m.domain.max = Eigen::Vector3d(x_end, g.belt_width + 0.02, c.feed_box.max.z() + 0.05);
  return DemModel::Build(std::move(m), out);
}

// Accumulates one time bin of crossings per material.
struct TimeBin {
  std::vector<long long> count;
  std::vector<double> sum_vx;
};

class PointRun {
 public:
  PointRun(const TransportStudyConfig& c, const SharedModel& shared, const DemModel& model, double belt_velocity,
           double mass_flow, uint64_t seed, bool snapshots)
      : c_(c),
        shared_(shared),
        model_(model),
        v_belt_(belt_velocity),
        flow_(mass_flow),
        snapshots_(snapshots),
        world_(model, c.threads),
        inlet_(model, FeedInletConfig{c.feed_box, mass_flow, shared.components, seed, 20}),
        edge_(c.edge_x, shared.material_of_shape, shared.mass_of_shape),
        raster_(OccupancyWindow{c.edge_x - c.occupancy_window_length, c.edge_x, 0.0, c.geometry.belt_width,
                                c.geometry.side_wall_height, c.occupancy_cell},
                static_cast<int>(c.materials.size())) {
    world_.AddSource(&inlet_);
    occupancy_samples_.assign(c.materials.size() + 1, {});
  }

  // progress(fraction of this point) is called now and then; checkpoint(steps done) when
  // the observer asks for one between two steps. Starts after `first_step` steps (a
  // resumed point, after LoadState).
  EngineError Run(RunObserver& observer, const std::function<void(double)>& progress,
                  const std::function<void(long long)>& checkpoint, long long first_step, TransportStudyResult* out);
  long long sphere_steps() const { return world_.profile().sphere_steps; }  // of this point so far
  double time() const { return world_.state().time; }
  // Checkpoints (docs/checkpoints.md): everything a point needs to continue bit for bit.
  // The occupancy raster is cleared at every sample and holds nothing between them.
  void SaveState(StateWriter* w) const;
  EngineError LoadState(StateReader* r);

 private:
  void Sample(TransportStudyResult* out);
  EngineError Snapshot();
  void Finish(double wall_seconds, TransportStudyResult* out);

  const TransportStudyConfig& c_;
  const SharedModel& shared_;
  const DemModel& model_;
  double v_belt_, flow_;
  bool snapshots_;
  DemWorld world_;
  FeedInlet inlet_;
  EdgeCounter edge_;
  OccupancyRaster raster_;
  std::vector<EdgeCrossing> crossings_;
  size_t bin_start_ = 0;                    // first crossing of the current time bin
  std::vector<std::vector<double>> occupancy_samples_;  // [material + 1] after warm-up; [0] = all
  long long peak_ = 0;
};

EngineError PointRun::Run(RunObserver& observer, const std::function<void(double)>& progress,
                          const std::function<void(long long)>& checkpoint, long long first_step,
                          TransportStudyResult* out) {
  const auto t0 = Clock::now();
  const double dt = c_.dem.time_step;
  const long long steps = std::llround(c_.duration / dt);
  const long long sample_every = std::max(1LL, std::llround(c_.sample_interval / dt));
  const long long snapshot_every = c_.snapshot_interval > 0.0 ? std::max(1LL, std::llround(c_.snapshot_interval / dt)) : 0;
  const long long report_every = std::max(1LL, steps / 200);
  // A study that writes snapshots takes no checkpoints: the snapshot file of an earlier
  // attempt is not carried over, and a resumed study would lack it.
  const bool can_checkpoint = !(c_.snapshot_interval > 0.0);
  for (long long k = first_step + 1; k <= steps; ++k) {
    if (EngineError e = world_.Step(); !e.ok()) {
      e.message = Format("transport point v_belt = %.3g m/s, mass flow = %.3g kg/s: ", v_belt_, flow_) + e.message;
      return e;
    }
    edge_.Observe(world_, &crossings_);
    peak_ = std::max(peak_, static_cast<long long>(world_.state().size()));
    if (k % sample_every == 0) Sample(out);
    if (snapshots_ && snapshot_every > 0 && k % snapshot_every == 0) {
      if (EngineError e = Snapshot(); !e.ok()) return e;
    }
    if (k % report_every == 0) {
      if (observer.ShouldStop()) return EngineError::Cancelled();
      progress(static_cast<double>(k) / static_cast<double>(steps));
    }
    if (can_checkpoint && k < steps && observer.ShouldCheckpoint()) checkpoint(k);
  }
  Finish(std::chrono::duration<double>(Clock::now() - t0).count(), out);
  return EngineError::Ok();
}

void PointRun::Sample(TransportStudyResult* out) {
  const DemState& s = world_.state();
  const auto& shapes = model_.config().shapes;
  raster_.Clear();
  const double window_lo = c_.edge_x - c_.occupancy_window_length - 0.02;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s.position[i].x() < window_lo || s.position[i].x() > c_.edge_x + 0.02) continue;
    const ClumpShape& shape = shapes[s.shape[i]];
    const int material = shared_.material_of_shape[s.shape[i]];
    for (size_t k = 0; k < shape.offsets.size(); ++k) {
      raster_.AddSphere(s.position[i] + s.orientation[i] * shape.offsets[k], shape.radii[k], material);
    }
  }
  const int materials = static_cast<int>(c_.materials.size());
  const bool steady = s.time >= c_.warmup - 1e-12;
  TimeBin bin{std::vector<long long>(materials + 1, 0), std::vector<double>(materials + 1, 0.0)};
  for (size_t i = bin_start_; i < crossings_.size(); ++i) {
    for (int slot : {0, crossings_[i].material + 1}) {
      ++bin.count[slot];
      bin.sum_vx[slot] += crossings_[i].velocity.x();
    }
  }
  bin_start_ = crossings_.size();
  for (int slot = 0; slot <= materials; ++slot) {
    const double occupancy = raster_.Fraction(slot - 1);
    if (steady) occupancy_samples_[slot].push_back(occupancy);
    TransportTimeSample row;
    row.belt_velocity = v_belt_;
    row.mass_flow = flow_;
    row.time = s.time;
    row.material = slot == 0 ? "" : c_.materials[slot - 1].name;
    row.crossings = bin.count[slot];
    row.mean_velocity = bin.count[slot] > 0 ? bin.sum_vx[slot] / static_cast<double>(bin.count[slot]) : kNaN;
    row.occupancy = occupancy;
    row.clumps_in_scene = static_cast<long long>(s.size());
    out->time_series.push_back(row);
  }
}

void PointRun::SaveState(StateWriter* w) const {
  world_.SaveState(w);
  inlet_.SaveState(w);
  edge_.SaveState(w);
  w->Section("transport_point");
  w->Vector(crossings_, [](StateWriter& o, const EdgeCrossing& x) {
    o.Pod(x.time);
    o.Pod(x.clump);
    o.Pod<int32_t>(x.material);
    o.Pod(x.mass);
    o.Dense(x.velocity);
  });
  w->Pod<uint64_t>(bin_start_);
  w->Vector(occupancy_samples_, [](StateWriter& o, const std::vector<double>& v) { o.PodVector(v); });
  w->Pod<int64_t>(peak_);
}

EngineError PointRun::LoadState(StateReader* r) {
  if (EngineError e = world_.LoadState(r); !e.ok()) return e;
  if (EngineError e = inlet_.LoadState(r); !e.ok()) return e;
  if (!edge_.LoadState(r) || !r->Section("transport_point")) return r->error();
  const int materials = static_cast<int>(c_.materials.size());
  const bool crossings_ok = r->Vector(&crossings_, [materials](StateReader& in, EdgeCrossing* x) {
    int32_t material = 0;
    const bool ok = in.Pod(&x->time) && in.Pod(&x->clump) && in.Pod(&material) && in.Pod(&x->mass) &&
                    in.Dense(&x->velocity);
    x->material = material;
    return ok && (material >= 0 && material < materials ? true : in.Fail("an edge crossing of an unknown material"));
  });
  uint64_t bin_start = 0;
  int64_t peak = 0;
  if (!crossings_ok || !r->Pod(&bin_start) ||
      !r->Vector(&occupancy_samples_, [](StateReader& in, std::vector<double>* v) { return in.PodVector(v); }) ||
      !r->Pod(&peak)) {
    return r->error();
  }
  if (bin_start > crossings_.size() || occupancy_samples_.size() != c_.materials.size() + 1) {
    r->Fail("the transport point's tables do not fit its crossings or materials");
    return r->error();
  }
  bin_start_ = static_cast<size_t>(bin_start);
  peak_ = peak;
  return EngineError::Ok();
}

EngineError PointRun::Snapshot() {
  const DemState& s = world_.state();
  const auto& shapes = model_.config().shapes;
  ParticleSnapshot frame;
  frame.time = s.time;
  for (size_t i = 0; i < s.size(); ++i) {
    const ClumpShape& shape = shapes[s.shape[i]];
    const Eigen::Vector3d omega = s.orientation[i] * s.body_rate[i];
    for (size_t k = 0; k < shape.offsets.size(); ++k) {
      const Eigen::Vector3d arm = s.orientation[i] * shape.offsets[k];
      frame.centre.push_back(s.position[i] + arm);
      frame.radius.push_back(shape.radii[k]);
      frame.velocity.push_back(s.velocity[i] + omega.cross(arm));
      frame.clump_id.push_back(s.id[i]);
      frame.material.push_back(shared_.material_of_shape[s.shape[i]]);
    }
  }
  return c_.snapshots->Write(frame);
}

void PointRun::Finish(double wall_seconds, TransportStudyResult* out) {
  const int materials = static_cast<int>(c_.materials.size());
  const double window = c_.duration - c_.warmup;
  for (int m = 0; m < materials; ++m) {
    std::vector<double> vx;
    double mass = 0.0, lateral = 0.0;
    for (const EdgeCrossing& x : crossings_) {
      if (x.material != m || x.time < c_.warmup) continue;
      vx.push_back(x.velocity.x());
      mass += x.mass;
      lateral += std::abs(x.velocity.y());
    }
    const SampleSummary sum = Summarise(vx);
    TransportEdgeStats e;
    e.belt_velocity = v_belt_;
    e.mass_flow = flow_;
    e.material = c_.materials[m].name;
    e.count = sum.count;
    e.mass_flow_at_edge = mass / window;
    e.mean_velocity = sum.mean;
    e.velocity_std = sum.std;
    e.velocity_p05 = sum.p05;
    e.velocity_p95 = sum.p95;
    e.mean_lateral_velocity = vx.empty() ? kNaN : lateral / static_cast<double>(vx.size());
    const SampleSummary occ = Summarise(occupancy_samples_[m + 1]);
    e.occupancy = occ.mean;
    e.slip = 1.0 - sum.mean / v_belt_;
    out->edge.push_back(e);

    const double width = c_.histogram_max_velocity / c_.histogram_bins;
    std::vector<long long> counts(c_.histogram_bins, 0);
    for (double v : vx) {
      const int b = std::clamp(static_cast<int>(std::floor(v / width)), 0, c_.histogram_bins - 1);
      ++counts[b];
    }
    for (int b = 0; b < c_.histogram_bins; ++b) {
      out->histogram.push_back({v_belt_, flow_, c_.materials[m].name, b * width, (b + 1) * width, counts[b],
                                vx.empty() ? 0.0 : static_cast<double>(counts[b]) / static_cast<double>(vx.size())});
    }
  }
  TransportPointSummary p;
  p.belt_velocity = v_belt_;
  p.mass_flow = flow_;
  const SampleSummary occ = Summarise(occupancy_samples_[0]);
  p.occupancy = occ.mean;
  p.occupancy_std = occ.std;
  p.inserted = inlet_.inserted();
  p.crossed = static_cast<long long>(crossings_.size());
  for (const RemovedClump& r : world_.removed()) p.lost += edge_.Crossed(r.id) ? 0 : 1;
  p.inlet_deferred = inlet_.deferred();
  p.peak_clumps = peak_;
  p.steps = world_.profile().steps;
  p.sphere_steps = world_.profile().sphere_steps;
  p.wall_time_seconds = wall_seconds;
  p.sphere_steps_per_second = wall_seconds > 0.0 ? static_cast<double>(p.sphere_steps) / wall_seconds : 0.0;
  out->points.push_back(p);
}

// Independent, reproducible streams per point: splitmix64 of (seed, point index).
uint64_t PointSeed(uint64_t seed, uint64_t point) {
  uint64_t z = seed + 0x9e3779b97f4a7c15ull * (point + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace

namespace {

// RunTransportStudy and ResumeTransportStudy: `resume` null for a fresh study.
// *state_refused is set when the state was refused before anything ran.
EngineError RunOrResume(const TransportStudyConfig& config, RunObserver& observer, TransportStudyResult* out,
                        const std::string* resume, bool* state_refused) {
  if (EngineError e = Validate(config); !e.ok()) return e;
  const auto t0 = Clock::now();
  const SharedModel shared = BuildShared(config);
  // Build every point's model before running any, so that a bad pair table or step is
  // refused before hours of simulation.
  std::vector<DemModel> models(config.belt_velocities.size());
  for (size_t v = 0; v < config.belt_velocities.size(); ++v) {
    if (EngineError e = BuildModel(config, shared, config.belt_velocities[v], &models[v]); !e.ok()) return e;
  }
  const size_t points = config.belt_velocities.size() * config.mass_flows.size();
  const long long steps_per_point = std::llround(config.duration / config.dem.time_step);
  const uint64_t fingerprint = TransportConfigFingerprint(config);

  TransportStudyResult result;
  result.threads = std::max(1, config.threads);
  StateReader reader;
  TransportStateHeader header;
  if (resume != nullptr) {
    auto refuse = [&](EngineError e) {
      if (state_refused != nullptr) *state_refused = true;
      return e;
    };
    if (EngineError e = StateReader::Open(*resume, kTransportStateKind, &reader); !e.ok()) return refuse(e);
    if (EngineError e = ReadTransportHeader(&reader, &header); !e.ok()) return refuse(e);
    if (header.fingerprint != fingerprint || header.point_count != static_cast<int64_t>(points) ||
        header.step_count != steps_per_point || header.point < 0 || header.point >= header.point_count ||
        header.step < 0 || header.step >= header.step_count || header.threads != result.threads) {
      reader.Fail("the state belongs to another configuration (the config fingerprint, point or step count differs)");
      return refuse(reader.error());
    }
    if (!ReadTransportRows(&reader, &result)) return refuse(reader.error());
  } else if (config.snapshot_interval > 0.0) {
    std::vector<std::string> names;
    for (const TransportMaterial& m : config.materials) names.push_back(m.name);
    if (EngineError e = config.snapshots->Begin(names); !e.ok()) return e;
  }

  size_t index = 0;
  for (double flow : config.mass_flows) {
    for (size_t v = 0; v < config.belt_velocities.size(); ++v, ++index) {
      if (resume != nullptr && static_cast<int64_t>(index) < header.point) continue;  // finished before
      const double v_belt = config.belt_velocities[v];
      const bool resumed_point = resume != nullptr && static_cast<int64_t>(index) == header.point;
      PointRun run(config, shared, models[v], v_belt, flow, PointSeed(config.seed, index),
                   index == 0 && resume == nullptr);
      long long first_step = 0;
      if (resumed_point) {
        if (EngineError e = run.LoadState(&reader); !e.ok()) {
          if (state_refused != nullptr) *state_refused = true;
          return e;
        }
        if (EngineError e = reader.Finish(); !e.ok()) {
          if (state_refused != nullptr) *state_refused = true;
          return e;
        }
        first_step = header.step;
      }
      const auto progress = [&](double f) {
        RunProgress p;
        p.fraction = (static_cast<double>(index) + f) / static_cast<double>(points);
        p.detail = Format("v_belt %.2f m/s, %.0f g/s: %.0f %%", v_belt, flow * 1e3, 100.0 * f);
        p.step_index = static_cast<long long>(index);
        p.step_count = static_cast<long long>(points);
        p.elapsed_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
        p.sphere_steps = run.sphere_steps();
        for (const auto& done : result.points) p.sphere_steps += done.sphere_steps;
        observer.OnProgress(p);
      };
      const auto checkpoint = [&](long long k) {
        StateWriter w(kTransportStateKind);
        TransportStateHeader h;
        h.point = static_cast<int64_t>(index);
        h.point_count = static_cast<int64_t>(points);
        h.step = k;
        h.step_count = steps_per_point;
        h.time = run.time();
        h.threads = result.threads;
        h.fingerprint = fingerprint;
        WriteTransportHeader(h, &w);
        WriteTransportRows(result, &w);
        run.SaveState(&w);
        observer.OnCheckpoint(w.Finish(), run.time());
      };
      if (EngineError e = run.Run(observer, progress, checkpoint, first_step, &result); !e.ok()) return e;
    }
  }
  result.wall_time_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  *out = std::move(result);
  return EngineError::Ok();
}

}  // namespace

EngineError RunTransportStudy(const TransportStudyConfig& config, RunObserver& observer, TransportStudyResult* out) {
  return RunOrResume(config, observer, out, nullptr, nullptr);
}

EngineError ResumeTransportStudy(const TransportStudyConfig& config, const std::string& state, RunObserver& observer,
                                 TransportStudyResult* out, bool* state_refused) {
  if (state_refused != nullptr) *state_refused = false;
  // The study continues with the thread count it started with.
  StateReader r;
  TransportStateHeader h;
  EngineError e = StateReader::Open(state, kTransportStateKind, &r);
  if (e.ok()) e = ReadTransportHeader(&r, &h);
  if (!e.ok()) {
    if (state_refused != nullptr) *state_refused = true;
    return e;
  }
  TransportStudyConfig c = config;
  c.threads = h.threads;
  c.snapshot_interval = 0.0;
  c.snapshots = nullptr;
  return RunOrResume(c, observer, out, &state, state_refused);
}

EngineError InspectTransportState(const std::string& state, TransportStateInfo* out) {
  StateReader r;
  if (EngineError e = StateReader::Open(state, kTransportStateKind, &r); !e.ok()) return e;
  TransportStateHeader h;
  if (EngineError e = ReadTransportHeader(&r, &h); !e.ok()) return e;
  out->engine_version = h.engine_version;
  out->point = h.point;
  out->point_count = h.point_count;
  out->step = h.step;
  out->step_count = h.step_count;
  out->simulated_time = h.time;
  out->threads = h.threads;
  return EngineError::Ok();
}

}  // namespace sorter::engine::dem
