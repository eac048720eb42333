// The calibration run kinds as worker jobs: map, run, write the result file.
//
// Progress: the engine's experiments poll ShouldStop (so a job cancels mid-run) but report
// no progress of their own, so each job runs its experiment one unit at a time (one seed,
// or one speed and seed: each is its own DEM world, exactly as the engine's own loop runs
// them) and reports after every unit; the calibration reports after every experiment
// evaluation of its fit. The summaries are the engine's (sample_spread.h) over the units.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "engine/dem/calibration/sample_spread.h"
#include "scenario/calibration_convert.h"
#include "worker/calibration_result_convert.h"
#include "worker/run_calibration.h"
#include "worker/run_common.h"

namespace sorter::worker {
// The scenario compiler's names (scenario/): validation, compilation, sweeps, run kinds.
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

namespace dem = engine::dem;
using Clock = std::chrono::steady_clock;

// 0 = the request's threads; 0 there = all cores.
int Threads(int configured, const RunRequest& request) {
  const int threads = configured > 0 ? configured : request.threads;
  return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// Counts finished units of work and tells the observer after each.
class UnitProgress {
 public:
  UnitProgress(engine::RunObserver& observer, long long units) : observer_(observer), units_(std::max(1LL, units)) {}
  void Done(const std::string& detail) {
    ++done_;
    engine::RunProgress p;
    // A fit may stop before its budget: never claim to be finished before the end.
    p.fraction = std::min(0.99, static_cast<double>(done_) / static_cast<double>(units_));
    p.detail = detail;
    p.step_index = done_;
    p.step_count = std::max(done_, units_);
    p.elapsed_seconds = std::chrono::duration<double>(Clock::now() - start_).count();
    observer_.OnProgress(p);
  }
  double Elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  engine::RunObserver& observer_;
  long long units_;
  long long done_ = 0;
  Clock::time_point start_ = Clock::now();
};

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

Status Finish(const RunRequest& request, const char* kind, const v1::Scenario& effective, uint64_t seed, int threads,
              double wall_time_seconds, v1::Results out, v1::Results* results) {
  FillProvenance(seed, threads, wall_time_seconds, out.mutable_provenance());
  if (Status s = WriteRunResults(request, kind, effective, &out); !s.ok()) return s;
  *results = std::move(out);
  return Status::Ok();
}

// The DEM experiments of the calibration, reporting each evaluation.
class ReportingExperiments : public dem::CalibrationExperiments {
 public:
  ReportingExperiments(dem::CalibrationExperiments& inner, UnitProgress& progress)
      : inner_(inner), progress_(progress) {}
  engine::EngineError StaticAngle(const engine::MaterialPairTable& pairs, double* angle_deg) override {
    engine::EngineError e = inner_.StaticAngle(pairs, angle_deg);
    if (e.ok()) progress_.Done("static repose: " + Number(*angle_deg) + " deg");
    return e;
  }
  engine::EngineError DrumAngles(const engine::MaterialPairTable& pairs, std::vector<double>* angles_deg) override {
    engine::EngineError e = inner_.DrumAngles(pairs, angles_deg);
    if (e.ok()) {
      std::string detail = "rotating drum:";
      for (double a : *angles_deg) detail += " " + Number(a);
      progress_.Done(detail + " deg");
    }
    return e;
  }
  engine::EngineError PlateFractions(const engine::MaterialPairTable& pairs, std::array<double, 2>* f) override {
    engine::EngineError e = inner_.PlateFractions(pairs, f);
    if (e.ok()) progress_.Done("plate impact: m1 " + Number((*f)[0]) + ", m2 " + Number((*f)[1]));
    return e;
  }

 private:
  dem::CalibrationExperiments& inner_;
  UnitProgress& progress_;
};

// Takes the experiment's compiled config, picks the threads and validates.
template <class Config>
Status Prepare(RunConfig& compiled, const RunRequest& request, engine::EngineError (*validate)(const Config&),
               Config* config) {
  *config = std::get<Config>(std::move(compiled));
  config->threads = Threads(config->threads, request);
  return ToStatus(validate(*config));
}

// Runs `config` once per seed (a copy holding that seed alone, its own DEM world as in the
// engine's loop) and hands each result to take(seed, result), which names the unit done.
template <class Result, class Config, class EngineRun, class Take>
Status RunEachSeed(const Config& config, EngineRun engine_run, engine::RunObserver& observer, UnitProgress& progress,
                   Take take) {
  for (uint64_t seed : config.seeds) {
    Config one = config;
    one.seeds = {seed};
    Result r;
    if (Status s = ToStatus(engine_run(one, observer, &r)); !s.ok()) return s;
    progress.Done(take(seed, r));
  }
  return Status::Ok();
}

}  // namespace

Status RunStaticReposeJob(RunConfig& compiled, const v1::Scenario& scenario, const RunRequest& request, engine::RunObserver& observer,
                          v1::Results* results) {
  dem::StaticReposeConfig config;
  if (Status s = Prepare(compiled, request, &dem::ValidateStaticRepose, &config); !s.ok()) return s;

  UnitProgress progress(observer, static_cast<long long>(config.seeds.size()));
  dem::StaticReposeResult all;
  std::vector<double> angles;
  const Status run = RunEachSeed<dem::StaticReposeResult>(
      config, &dem::RunStaticRepose, observer, progress, [&](uint64_t seed, const dem::StaticReposeResult& r) {
        all.runs.push_back(r.runs.front());
        angles.push_back(r.runs.front().angle_deg);
        return "static repose seed " + std::to_string(seed) + ": " + Number(angles.back()) + " deg";
      });
  if (!run.ok()) return run;
  const dem::SampleSpread spread = dem::Spread(angles);
  all.mean_angle_deg = spread.mean;
  all.std_angle_deg = spread.std;

  v1::Results out;
  *out.mutable_static_repose() = ToStaticReposeResult(all);
  return Finish(request, "static_repose", FromStaticReposeConfig(config, scenario), config.seeds.front(),
                config.threads, progress.Elapsed(), std::move(out), results);
}

Status RunRotatingDrumJob(RunConfig& compiled, const v1::Scenario& scenario, const RunRequest& request, engine::RunObserver& observer,
                          v1::Results* results) {
  dem::RotatingDrumConfig config;
  if (Status s = Prepare(compiled, request, &dem::ValidateRotatingDrum, &config); !s.ok()) return s;

  UnitProgress progress(observer, static_cast<long long>(config.speeds_rpm.size() * config.seeds.size()));
  dem::RotatingDrumResult all;
  all.critical_speed_rpm = dem::CriticalDrumSpeedRpm(config.radius, config.gravity);
  for (double rpm : config.speeds_rpm) {
    dem::RotatingDrumConfig at_speed = config;
    at_speed.speeds_rpm = {rpm};
    std::vector<double> angles, centroid_angles;
    const Status run = RunEachSeed<dem::RotatingDrumResult>(
        at_speed, &dem::RunRotatingDrum, observer, progress, [&](uint64_t seed, const dem::RotatingDrumResult& r) {
          const dem::RotatingDrumPoint& p = r.points.front();
          all.points.push_back(p);
          angles.push_back(p.angle_deg);
          centroid_angles.push_back(p.centroid_angle_deg);
          return "rotating drum " + Number(rpm) + " rpm seed " + std::to_string(seed) + ": " + Number(p.angle_deg) +
                 " deg";
        });
    if (!run.ok()) return run;
    const dem::SampleSpread s = dem::Spread(angles);
    all.speeds.push_back({rpm, s.mean, s.std, dem::Spread(centroid_angles).mean});
  }

  v1::Results out;
  *out.mutable_rotating_drum() = ToRotatingDrumResult(all, config.radius);
  return Finish(request, "rotating_drum", FromRotatingDrumConfig(config, scenario), config.seeds.front(),
                config.threads, progress.Elapsed(), std::move(out), results);
}

Status RunPlateImpactJob(RunConfig& compiled, const v1::Scenario& scenario, const RunRequest& request, engine::RunObserver& observer,
                         v1::Results* results) {
  dem::PlateImpactConfig config;
  if (Status s = Prepare(compiled, request, &dem::ValidatePlateImpact, &config); !s.ok()) return s;

  UnitProgress progress(observer, static_cast<long long>(config.seeds.size()));
  dem::PlateImpactResult all;
  std::array<std::vector<double>, 3> fractions;
  const Status run = RunEachSeed<dem::PlateImpactResult>(
      config, &dem::RunPlateImpact, observer, progress, [&](uint64_t seed, const dem::PlateImpactResult& r) {
        const dem::PlateImpactRun& x = r.runs.front();
        all.runs.push_back(x);
        for (int k = 0; k < 3; ++k) fractions[k].push_back(x.fractions[k]);
        return "plate impact seed " + std::to_string(seed) + ": m1 " + Number(x.fractions[0]) + ", m2 " +
               Number(x.fractions[1]) + ", m3 " + Number(x.fractions[2]);
      });
  if (!run.ok()) return run;
  for (int k = 0; k < 3; ++k) {
    const dem::SampleSpread s = dem::Spread(fractions[k]);
    all.mean_fractions[k] = s.mean;
    all.std_fractions[k] = s.std;
  }

  v1::Results out;
  *out.mutable_plate_impact() = ToPlateImpactResult(all);
  return Finish(request, "plate_impact", FromPlateImpactConfig(config, scenario), config.seeds.front(),
                config.threads, progress.Elapsed(), std::move(out), results);
}

Status RunCalibrationJob(RunConfig& compiled, const v1::Scenario& scenario, const RunRequest& request, engine::RunObserver& observer,
                         v1::Results* results) {
  CalibrationJobConfig config = std::get<CalibrationJobConfig>(std::move(compiled));
  for (int* threads : {&config.static_repose.threads, &config.rotating_drum.threads, &config.plate_impact.threads}) {
    *threads = Threads(*threads, request);
  }
  const size_t speeds = config.rotating_drum.speeds_rpm.size();
  for (const engine::EngineError& e :
       {dem::ValidateStaticRepose(config.static_repose), dem::ValidateRotatingDrum(config.rotating_drum),
        dem::ValidatePlateImpact(config.plate_impact), dem::ValidateCalibration(config.calibration, speeds)}) {
    if (Status s = ToStatus(e); !s.ok()) return s;
  }

  // The budget: every stage at most max_evaluations, then the two verification runs and,
  // with sensitivity, two evaluations of each experiment per parameter.
  const dem::CalibrationConfig& k = config.calibration;
  const long long parameters = static_cast<long long>(k.static_repose.size() + k.drum.size() + k.plate.size());
  const long long units = 3LL * k.search.max_evaluations + 2 + (k.sensitivity ? 6 * parameters : 0);
  UnitProgress progress(observer, units);
  dem::DemCalibrationExperiments experiments(config.static_repose, config.rotating_drum, config.plate_impact, observer);
  ReportingExperiments reporting(experiments, progress);
  dem::CalibrationResult fit;
  if (Status s = ToStatus(dem::RunCalibration(k, reporting, speeds, &fit)); !s.ok()) return s;

  v1::Results out;
  *out.mutable_calibration() = ToCalibrationResult(fit, k);
  return Finish(request, "calibration", FromCalibrationJobConfig(config, scenario), config.static_repose.seeds.front(),
                config.static_repose.threads, progress.Elapsed(), std::move(out), results);
}

}  // namespace sorter::worker
