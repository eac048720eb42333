#include "scenario/job_cost.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>
#include <tuple>
#include <variant>

#include "engine/dem/clump/mass_properties.h"
#include "scenario/compile.h"
#include "scenario/run_kinds.h"
#include "scenario/sweep_expansion.h"
#include "scenario/sweep_validation.h"

namespace sorter::scenario {
namespace {

namespace dem = engine::dem;

// A 2D flight is integrated for at most this long (seed §5: edge to container in
// ~0.1-0.3 s; the model stops a flight when it lands).
constexpr double kFlightSeconds = 0.5;
// After the belt edge a fed particle flies to a container or out of the domain.
constexpr double kAfterEdgeSeconds = 0.3;
// A feed particle travels the chute and belt slower than the belt moves while it
// accelerates; twice the belt time covers that (measured: tests/scenario/job_cost_test.cc).
constexpr double kBeltTimeFactor = 2.0;
// Result file sizes: fixed part (scenario JSON, provenance, attributes) and per row.
constexpr double kFileOverheadBytes = 64 << 10;
constexpr double kFateRowBytes = 96;
constexpr double kNozzleLogRowBytes = 72;
// A shadow prediction row (SortingPredictionRow: 8 numbers, 2 short texts); three per
// detected particle, one per model.
constexpr double kPredictionRowBytes = 112;
constexpr double kTimeSeriesRowBytes = 80;
constexpr double kParticleRowBytes = 120;  // a final state or snapshot row
constexpr double kTableRowBytes = 200;     // adjustment, rates, histogram rows

// A count from an estimate: rounded up, saturated (an estimate past int64 is refused by
// any limit anyway, and a cast of it would be undefined).
int64_t Count(double v) {
  if (!(v > 0.0)) return 0;
  if (v >= 9.0e18) return int64_t{9'000'000'000'000'000'000};
  return static_cast<int64_t>(std::ceil(v));
}

// Mean mass and sphere count of a library's templates (the feed picks templates
// uniformly within a material, feed_inlet.h). Computed once per library: the lattice of
// mass_properties.h on a coarse grid (a few per cent suffices for an estimate).
struct LibraryStats {
  double mean_mass = 0.0;     // kg
  double mean_spheres = 1.0;
  double bounding_radius = 0.0;  // m, largest over the templates, about their sphere centroid
};

LibraryStats StatsOf(const engine::ClumpLibrary& library, double single_sphere_mass = 0.0,
                     double single_sphere_radius = 0.0) {
  if (library.templates.empty()) return {single_sphere_mass, 1.0, single_sphere_radius};
  using Key = std::tuple<std::string, double, size_t>;
  static std::mutex mu;
  static std::map<Key, LibraryStats> cache;
  const Key key{library.material, library.density, library.templates.size()};
  {
    std::lock_guard lock(mu);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
  }
  engine::MassPropertiesConfig coarse;
  coarse.cells_per_axis = 16;
  coarse.replicas = 1;
  double mass = 0.0, spheres = 0.0, bounding = 0.0;
  for (const engine::ClumpTemplate& t : library.templates) {
    mass += engine::ComputeMassProperties(t, library.density, coarse).mass;
    spheres += t.sphere_count();
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& o : t.offsets) centroid += o;
    centroid /= std::max<double>(1.0, static_cast<double>(t.offsets.size()));
    for (size_t i = 0; i < t.offsets.size(); ++i) {
      bounding = std::max(bounding, (t.offsets[i] - centroid).norm() + t.radii[i]);
    }
  }
  const double n = static_cast<double>(library.templates.size());
  const LibraryStats stats{mass / n, spheres / n, bounding};
  std::lock_guard lock(mu);
  cache.emplace(key, stats);
  return stats;
}

// A mass-flow feed of materials with these stats and mass fractions.
struct FeedRate {
  double clumps_per_second = 0.0;
  double spheres_per_second = 0.0;
};

template <typename Material>
FeedRate FeedRateOf(const std::vector<Material>& materials, double mass_flow) {
  FeedRate r;
  for (const Material& m : materials) {
    const LibraryStats s = StatsOf(m.library);
    if (!(s.mean_mass > 0.0)) continue;
    const double clumps = mass_flow * m.mass_fraction / s.mean_mass;
    r.clumps_per_second += clumps;
    r.spheres_per_second += clumps * s.mean_spheres;
  }
  return r;
}

// How long a fed particle stays in the scene: the fall from the top of the feed box, the
// chute and the belt up to the edge at kBeltTimeFactor x the belt's time, then the flight.
double ResidenceSeconds(const engine::geometry::Aabb& feed_box, double belt_velocity, double gravity) {
  const double fall = std::sqrt(2.0 * std::max(feed_box.max.z(), 0.0) / std::max(gravity, 0.1));
  const double belt = kBeltTimeFactor * std::abs(feed_box.min.x()) / std::max(belt_velocity, 0.05);
  return fall + belt + kAfterEdgeSeconds;
}

// One DEM run: `spheres` placed at the start plus a feed for `duration` at step `dt`.
JobCost DemRunCost(double duration, double dt, double spheres, double clumps, const FeedRate& feed,
                   double residence) {
  JobCost c;
  const double steps = std::ceil(duration / dt);
  const double t_in = std::min(duration, residence);
  // Spheres of the feed in the scene: rising at the feed rate until the first particles
  // leave, then level. Integrated over the run and divided by the step.
  const double fed_sphere_seconds =
      feed.spheres_per_second * (t_in * t_in / 2.0 + t_in * std::max(duration - residence, 0.0));
  c.sphere_steps = spheres * steps + fed_sphere_seconds / dt;
  c.simulated_seconds = duration;
  c.peak_particles = Count(clumps + feed.clumps_per_second * t_in);
  c.runs = 1;
  return c;
}

// The GA of one material at one velocity, both stages, at max_generations.
double GaFlightSteps(const engine::AdjustmentStudyConfig& a, size_t representatives) {
  const double per_flight = std::ceil(kFlightSeconds / a.integration.time_step);
  return 2.0 * a.ga.population * a.ga.max_generations * static_cast<double>(representatives) * per_flight;
}

size_t RepresentativesOf(const engine::MaterialSpec& m) {
  return m.representatives.empty() ? static_cast<size_t>(2 * m.mass_count) : 2 * m.representatives.size();
}

JobCost AdjustmentCost(const engine::AdjustmentStudyConfig& a) {
  JobCost c;
  for (const engine::MaterialSpec& m : a.materials) {
    c.flight_steps += static_cast<double>(a.belt_velocities.size()) * GaFlightSteps(a, RepresentativesOf(m));
  }
  if (a.work_precision.enabled) {
    // Twelve flights per ladder step and integrator, best of timing_repeats.
    double per_ladder = 0.0;
    for (double dt : a.work_precision.time_steps) per_ladder += std::ceil(kFlightSeconds / dt);
    const double ladders = static_cast<double>(a.work_precision.integrators.size() + 1);
    c.flight_steps += 12.0 * ladders * per_ladder * std::max(a.work_precision.timing_repeats, 1);
  }
  c.output_bytes = Count(kFileOverheadBytes + kTableRowBytes * static_cast<double>(
                                                                a.belt_velocities.size() * a.materials.size()));
  c.runs = Count(a.belt_velocities.size() * std::max<size_t>(a.materials.size(), 1));
  return c;
}

JobCost TransportCost(const dem::TransportStudyConfig& t) {
  JobCost total;
  for (double v : t.belt_velocities) {
    for (double flow : t.mass_flows) {
      JobCost point = DemRunCost(t.duration, t.dem.time_step, 0, 0, FeedRateOf(t.materials, flow),
                                 ResidenceSeconds(t.feed_box, v, t.gravity));
      const double bins = std::ceil(t.duration / t.sample_interval);
      point.output_bytes = Count(
          kTimeSeriesRowBytes * bins * static_cast<double>(t.materials.size() + 1) +
          kTableRowBytes * t.histogram_bins * static_cast<double>(t.materials.size()));
      total.Add(point);
    }
  }
  if (t.snapshot_interval > 0.0) {  // frames of the first point only
    const double frames = std::ceil(t.duration / t.snapshot_interval);
    total.output_bytes =
        Count(static_cast<double>(total.output_bytes) + frames * kParticleRowBytes * static_cast<double>(total.peak_particles));
  }
  total.output_bytes = Count(static_cast<double>(total.output_bytes) + kFileOverheadBytes);
  return total;
}

JobCost SortingCost(const engine::sorting::SortingRunConfig& s) {
  double spheres = 0.0;
  for (const engine::sorting::SortingParticle& p : s.particles) {
    const auto& lib = s.materials.at(static_cast<size_t>(p.material)).library;
    spheres += lib.templates.at(static_cast<size_t>(p.template_index)).sphere_count();
  }
  const FeedRate feed = FeedRateOf(s.materials, s.mass_flow);
  JobCost c = DemRunCost(s.duration, s.dem.time_step, spheres, static_cast<double>(s.particles.size()), feed,
                         ResidenceSeconds(s.feed_box, s.geometry.belt_velocity, s.gravity));
  if (s.arrangement_source == engine::sorting::ArrangementSource::kOptimiseAtMeasuredVelocity && !s.materials.empty()) {
    // The optimiser flies the first reject material (else the first), each template of its
    // library with its smallest and largest drag area (sorting_setup.cc).
    const engine::sorting::SortingMaterial* target = &s.materials.front();
    for (const auto& m : s.materials) {
      if (m.reject) {
        target = &m;
        break;
      }
    }
    c.flight_steps += GaFlightSteps(s.adjustment, 2 * target->library.templates.size());
  }
  const double fed = feed.clumps_per_second * s.duration + static_cast<double>(s.particles.size());
  double reject_share = 0.0;
  for (const auto& m : s.materials) reject_share += m.reject ? m.mass_fraction : 0.0;
  c.output_bytes = Count(kFileOverheadBytes + kFateRowBytes * fed +
                                        kNozzleLogRowBytes * 2.0 * fed * std::max(reject_share, 0.5) +
                                        kTableRowBytes * std::ceil(s.duration / s.rate_sample_interval) +
                                        (s.shadow_predictions ? 3.0 * kPredictionRowBytes * fed : 0.0));
  if (s.snapshot_interval > 0.0) {
    // Every sphere alive, each frame, and the jet grid once (at most 80^3/4 points, 12 B each).
    double spheres_per_clump = 0.0, templates = 0.0;
    for (const auto& m : s.materials) {
      for (const auto& t : m.library.templates) spheres_per_clump += t.sphere_count(), templates += 1.0;
    }
    spheres_per_clump = templates > 0.0 ? spheres_per_clump / templates : 1.0;
    c.output_bytes = Count(static_cast<double>(c.output_bytes) + 128e3 * 12.0 +
                           std::ceil(s.duration / s.snapshot_interval) * kParticleRowBytes * spheres_per_clump *
                               static_cast<double>(c.peak_particles));
  }
  return c;
}

JobCost SceneCost(const dem::SceneRunConfig& s) {
  double spheres = 0.0;
  for (const dem::SceneParticleConfig& p : s.particles) {
    spheres += s.shapes.at(static_cast<size_t>(p.shape)).spheres.sphere_count();
  }
  const double n = static_cast<double>(s.particles.size());
  JobCost c = DemRunCost(s.duration, s.dem.time_step, spheres, n, FeedRate{}, 0.0);
  double bytes = kFileOverheadBytes + kParticleRowBytes * n * 2.0 +
                 kTimeSeriesRowBytes * std::ceil(s.duration / std::max(s.sample_interval, 1e-9));
  if (s.snapshot_interval > 0.0) bytes += kParticleRowBytes * n * std::ceil(s.duration / s.snapshot_interval);
  c.output_bytes = Count(bytes);
  return c;
}

double SingleSphereMass(const dem::CalibrationParticles& p) {
  return p.sphere_density * 4.0 / 3.0 * M_PI * p.sphere_radius * p.sphere_radius * p.sphere_radius;
}

// Particles filled for a mass, and the spheres they hold.
void FillOf(const dem::CalibrationParticles& p, double mass, double* clumps, double* spheres) {
  const LibraryStats s = StatsOf(p.library, SingleSphereMass(p), p.sphere_radius);
  *clumps = s.mean_mass > 0.0 ? std::ceil(mass / s.mean_mass) : 0.0;
  *spheres = *clumps * s.mean_spheres;
}

double DensityOf(const dem::CalibrationParticles& p) {
  return p.library.templates.empty() ? p.sphere_density : p.library.density;
}

// The static repose as static_repose.cc builds it: the fill on a lattice of 2.1 bounding
// radii inside the cylinder, the cylinder a ring of sphere columns (lifted_cylinder.cc:
// centres 2.02 r_w apart) as tall as the fill plus 2 bounding radii, lifted from
// settle_time until it clears the fill's top, then rest_time without it.
JobCost StaticReposeCost(const dem::StaticReposeConfig& c) {
  const dem::CalibrationParticles& p = c.particles;
  const LibraryStats s = StatsOf(p.library, SingleSphereMass(p), p.sphere_radius);
  const double count = s.mean_mass > 0.0 ? std::max(1.0, std::round(c.fill_mass / s.mean_mass)) : 0.0;
  const double spheres = count * s.mean_spheres;
  const double br = std::max(s.bounding_radius, 1e-6);
  const double spacing = 2.1 * br;
  const double inner = std::max(c.cylinder_radius - 1.05 * br, spacing);
  const double per_layer = std::max(1.0, std::floor(M_PI * inner * inner / (spacing * spacing)));
  const double fill_top = spacing + std::ceil(count / per_layer) * spacing;
  const double rw = c.cylinder_sphere_radius;
  const double column_spacing = 2.02 * rw;
  const double around = std::max(6.0, std::floor(2.0 * M_PI * (c.cylinder_radius + rw) / column_spacing));
  const double cylinder = around * std::ceil((fill_top + 2.0 * br) / column_spacing);
  const double lift = (fill_top + rw) / c.lift_speed;
  const double dt = c.dem.time_step;
  JobCost run;
  run.simulated_seconds = c.settle_time + lift + c.rest_time;
  run.sphere_steps = (spheres + cylinder) * std::ceil((c.settle_time + lift) / dt) + spheres * std::ceil(c.rest_time / dt);
  run.peak_particles = Count(count + around);
  run.runs = 1;
  JobCost total;
  for (size_t i = 0; i < c.seeds.size(); ++i) total.Add(run);
  total.output_bytes = Count(kFileOverheadBytes);
  return total;
}

JobCost RotatingDrumCost(const dem::RotatingDrumConfig& c) {
  const double volume = M_PI * c.radius * c.radius * c.depth * c.fill_fraction * c.packing_fraction;
  double clumps = 0.0, spheres = 0.0;
  FillOf(c.particles, volume * DensityOf(c.particles), &clumps, &spheres);
  JobCost total;
  for (double rpm : c.speeds_rpm) {
    const double duration = c.settle_time + c.spin_up_revolutions * 60.0 / rpm + c.measure_time;
    for (size_t i = 0; i < c.seeds.size(); ++i) {
      total.Add(DemRunCost(duration, c.dem.time_step, spheres, clumps, FeedRate{}, 0.0));
    }
  }
  total.output_bytes = Count(kFileOverheadBytes);
  return total;
}

JobCost PlateImpactCost(const dem::PlateImpactConfig& c) {
  double clumps = 0.0, spheres = 0.0;
  FillOf(c.particles, c.drop_mass, &clumps, &spheres);
  JobCost total;
  for (size_t i = 0; i < c.seeds.size(); ++i) {
    total.Add(DemRunCost(c.max_time, c.dem.time_step, spheres, clumps, FeedRate{}, 0.0));
  }
  total.output_bytes = Count(kFileOverheadBytes);
  return total;
}

// Each stage spends at most its evaluation budget on its experiment; the verification
// reruns stages 1 and 2, and a sensitivity study two evaluations per parameter and stage.
JobCost CalibrationCost(const CalibrationJobConfig& j) {
  const JobCost stat = StaticReposeCost(j.static_repose);
  const JobCost drum = RotatingDrumCost(j.rotating_drum);
  const JobCost plate = PlateImpactCost(j.plate_impact);
  const int budget = std::max(j.calibration.search.max_evaluations, 1);
  JobCost total;
  auto times = [&total](const JobCost& c, double n) {
    JobCost scaled = c;
    scaled.sphere_steps *= n;
    scaled.simulated_seconds *= n;
    scaled.runs = Count(static_cast<double>(c.runs) * n);
    scaled.output_bytes = 0;
    total.Add(scaled);
  };
  const std::vector<dem::ParameterFit>* stages[] = {&j.calibration.static_repose, &j.calibration.drum,
                                                     &j.calibration.plate};
  const JobCost* experiments[] = {&stat, &drum, &plate};
  for (int s = 0; s < 3; ++s) {
    if (stages[s]->empty()) continue;
    double evaluations = budget;
    if (j.calibration.sensitivity) evaluations += 2.0 * static_cast<double>(stages[s]->size());
    times(*experiments[s], evaluations);
  }
  times(stat, 1.0);  // verification
  times(drum, 1.0);
  total.output_bytes = Count(kFileOverheadBytes);
  return total;
}

JobCost ConvergenceCost(const engine::convergence::ConvergenceConfig& c) {
  namespace cv = engine::convergence;
  JobCost total;
  const int repeats = std::max(c.timing_repeats, 1);
  switch (c.subject) {
    case cv::Subject::kFlight2D: {
      engine::AdjustmentStudyConfig study = c.flight_2d.study;
      study.belt_velocities.clear();  // no optimiser: the work-precision ladder only
      total = AdjustmentCost(study);
      break;
    }
    case cv::Subject::kEjection: {
      const auto& lib = c.ejection.sorting.materials.at(static_cast<size_t>(c.ejection.material)).library;
      const double spheres = lib.templates.at(static_cast<size_t>(c.ejection.template_index)).sphere_count();
      std::vector<double> steps = c.ejection.time_steps;
      if (!steps.empty()) steps.push_back(steps.back() / c.ejection.reference_refinement);
      for (double dt : steps) {
        for (int r = 0; r < repeats; ++r) total.Add(DemRunCost(c.ejection.flight_time, dt, spheres, 1, {}, 0));
      }
      break;
    }
    case cv::Subject::kCollision: {
      // Two spheres (or one and a plate) for a few contact times per rung.
      for (double per_contact : c.collision.steps_per_contact) {
        const double dt = c.collision.dem.contact_time / per_contact;
        for (int r = 0; r < repeats; ++r) {
          total.Add(DemRunCost(4.0 * c.collision.dem.contact_time, dt, 2, 2, {}, 0));
        }
      }
      break;
    }
    case cv::Subject::kSorting: {
      for (double dt : c.sorting.time_steps) {
        engine::sorting::SortingRunConfig rung = c.sorting.sorting;
        rung.dem.time_step = dt;
        for (int r = 0; r < repeats; ++r) total.Add(SortingCost(rung));
      }
      break;
    }
  }
  total.output_bytes = std::max<int64_t>(total.output_bytes, Count(kFileOverheadBytes));
  total.runs = std::max<int64_t>(total.runs, 1);
  return total;
}

// What the server compiles with: paths were checked by validation; nothing is read.
AssetPolicy NoFiles() {
  AssetPolicy p = AssetPolicy::LocalFiles();
  p.load = false;
  return p;
}

Status SweepCost(const v1::Scenario& s, JobCost* out) {
  // Each point is checked as the sorting job it will be, by the expansion the server's
  // sweep creation uses (ForEachSweepChild: the same message, naming the first failing
  // point and how many fail), before it is priced: a converter does not range-check, and
  // a base with dem.time_step 0 priced to NaN sphere-steps (found by tests/fuzz). The
  // point limit is the server's to apply when it expands the sweep.
  // Model and valve mode do not change what a point costs the DEM, nor the seed: points
  // that differ only in those share one compiled estimate.
  v1::JobSpec spec;
  *spec.mutable_scenario() = s;
  std::map<std::tuple<double, double, int>, JobCost> by_feed;
  JobCost total;
  Status compiled = Status::Ok();
  const Status valid = ForEachSweepChild(
      spec, std::numeric_limits<int>::max(), [&](const SweepPoint& p, const v1::JobSpec& child) {
        if (!compiled.ok()) return;
        const auto key = std::make_tuple(p.belt_velocity, p.mass_flow, p.mixture_index);
        auto it = by_feed.find(key);
        if (it == by_feed.end()) {
          CompiledScenario point;
          if (Status st = CompileSortingRun(child.scenario(), NoFiles(), &point); !st.ok()) {
            compiled = Status::InvalidArgument("spec.scenario.sweep: point " + std::to_string(p.index) + " (" +
                                               DescribeSweepPoint(p) + ") is not a valid sorting run: spec.scenario." +
                                               st.message());
            return;
          }
          it = by_feed.emplace(key, CostOfRun(point.config)).first;
        }
        total.Add(it->second);
      });
  if (!valid.ok()) return valid;
  if (!compiled.ok()) return compiled;
  *out = total;
  return Status::Ok();
}

// std::visit needs one callable for every alternative: a RunConfig alternative without a
// cost does not compile.
template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace

void JobCost::Add(const JobCost& o) {
  sphere_steps += o.sphere_steps;
  flight_steps += o.flight_steps;
  simulated_seconds += o.simulated_seconds;
  peak_particles = std::max(peak_particles, o.peak_particles);
  output_bytes = Count(static_cast<double>(output_bytes) + static_cast<double>(o.output_bytes));
  runs = Count(static_cast<double>(runs) + static_cast<double>(o.runs));
}

std::string JobCost::ToString() const {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%.3g sphere-steps, %.3g flight steps, %.4g s simulated, peak %lld particles, %.3g MB output "
                "over %lld runs",
                sphere_steps, flight_steps, simulated_seconds, static_cast<long long>(peak_particles),
                static_cast<double>(output_bytes) / 1e6, static_cast<long long>(runs));
  return buf;
}

JobCost CostOfRun(const RunConfig& config) {
  return std::visit(Overloaded{[](const std::monostate&) { return JobCost{}; },
                               [](const engine::AdjustmentStudyConfig& c) { return AdjustmentCost(c); },
                               [](const dem::TransportStudyConfig& c) { return TransportCost(c); },
                               [](const dem::SceneRunConfig& c) { return SceneCost(c); },
                               [](const engine::sorting::SortingRunConfig& c) { return SortingCost(c); },
                               [](const dem::StaticReposeConfig& c) { return StaticReposeCost(c); },
                               [](const dem::RotatingDrumConfig& c) { return RotatingDrumCost(c); },
                               [](const dem::PlateImpactConfig& c) { return PlateImpactCost(c); },
                               [](const CalibrationJobConfig& c) { return CalibrationCost(c); },
                               [](const engine::convergence::ConvergenceConfig& c) { return ConvergenceCost(c); }},
                    config);
}

Status EstimateJobCost(const v1::Scenario& s, JobCost* out) {
  *out = JobCost{};
  const RunKind* kind = FindRunKind(s.run_case());
  if (kind == nullptr) return Status::InvalidArgument("spec.scenario.run: required");
  if (kind->run_case == v1::Scenario::kSweep) return SweepCost(s, out);
  CompiledScenario compiled;
  if (Status st = kind->compile(s, NoFiles(), &compiled); !st.ok()) {
    return Status::InvalidArgument("spec.scenario: " + st.message());
  }
  *out = CostOfRun(compiled.config);
  return Status::Ok();
}

}  // namespace sorter::scenario
