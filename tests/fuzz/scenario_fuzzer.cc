// libFuzzer target (docs/load-and-faults.md, scripts/fuzz.sh): arbitrary bytes through
// every path a submitted scenario takes before a simulation starts.
//
//  1. The bytes as JSON -> sorter.v1.Scenario (JsonStringToMessage, as sorterd's HTTP API
//     and sorterctl parse scenario files), and as JSON of a whole JobSpec.
//  2. The bytes as binary protobuf -> sorter.v1.Scenario and -> sorter.v1.CreateJobRequest
//     (what arrives over gRPC).
//  3. Every parsed message through the server's CreateJob validation
//     (ValidateCreateJobRequest). A rejection must be INVALID_ARGUMENT with a non-empty
//     message whose first violation names a field ("spec.scenario....: ...").
//  4. Every accepted request through the server's one compile call (CompileCreateJobRequest:
//     the run kind, a finite cost >= 0 in every unit, or a refusal naming a field).
//  5. Every accepted scenario through the worker's conversion to the engine config of its
//     run kind (worker/*_convert.cc), the engine-side checks the worker runs before a
//     simulation (calibration experiments), and the reverse conversion to the effective
//     scenario written into result files; a sweep through the server's grid expansion
//     and the conversion of its first points. No simulation is run.
//
// Crashes and sanitizer reports (ASan, UBSan) are findings, and so is a rejection that
// names no field (abort). A conversion refusing an accepted scenario is a validation gap:
// reported on stderr, and an abort with SORTER_FUZZ_STRICT=1.
#include <google/protobuf/stubs/logging.h>
#include <google/protobuf/util/json_util.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/dem/calibration/plate_impact.h"
#include "engine/dem/calibration/rotating_drum.h"
#include "engine/dem/calibration/static_repose.h"
#include "scenario/compile.h"
#include "scenario/job_cost.h"
#include "scenario/run_kinds.h"
#include "scenario/scenario_validation.h"
#include "scenario/sweep_expansion.h"
#include "sorter/v1/sorter_service.pb.h"
#include "scenario/calibration_convert.h"
#include "scenario/convergence_convert.h"
#include "scenario/scenario_convert.h"
#include "scenario/scene_convert.h"
#include "scenario/sorting_convert.h"
#include "scenario/transport_convert.h"

namespace {

using sorter::Status;
namespace v1 = sorter::v1;
namespace w = sorter::scenario;

// Sweeps larger than this are validated but not expanded (the server refuses grids over
// --max-sweep-points, 500 by default, before expanding them).
constexpr uint64_t kMaxExpandedPoints = 1000;
constexpr int kConvertedPoints = 3;

bool Strict() {
  static const bool strict = [] {
    const char* v = std::getenv("SORTER_FUZZ_STRICT");
    return v != nullptr && std::string(v) == "1";
  }();
  return strict;
}

[[noreturn]] void Finding(const std::string& what, const google::protobuf::Message& input) {
  std::fprintf(stderr, "scenario_fuzzer: %s\ninput: %s\n", what.c_str(), input.ShortDebugString().c_str());
  std::abort();
}

// "spec.scenario.materials[0].mass_min: must be ..." -> the path before the first ": ".
bool NamesAField(const std::string& message) {
  const size_t colon = message.find(": ");
  if (colon == std::string::npos || colon == 0) return false;
  const std::string path = message.substr(0, colon);
  if (path.rfind("spec", 0) != 0 && path.rfind("request_id", 0) != 0) return false;
  for (const char c : path) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '[' || c == ']')) return false;
  }
  return true;
}

// A worker-side conversion of an accepted scenario failed.
void ConversionRefused(const std::string& kind, const std::string& error, const v1::Scenario& scenario) {
  if (error.empty()) Finding("the " + kind + " conversion refused an accepted scenario without a message", scenario);
  if (Strict()) Finding("validation gap: the " + kind + " conversion refused an accepted scenario: " + error, scenario);
}

template <class Config>
void CheckEngine(const char* kind, sorter::engine::EngineError (*validate)(const Config&), const Config& config,
                 const v1::Scenario& scenario) {
  const sorter::engine::EngineError e = validate(config);
  if (!e.ok() && Strict()) Finding(std::string("validation gap: the engine refused an accepted ") + kind, scenario);
}

void Convert(const v1::Scenario& scenario, int depth);

void ConvertSweep(const v1::Scenario& scenario, int depth) {
  if (depth > 0) return;
  if (sorter::scenario::AxesOf(scenario.sweep()).Points() > kMaxExpandedPoints) return;
  const std::vector<sorter::scenario::SweepPoint> points = sorter::scenario::ExpandSweepPoints(scenario);
  for (size_t i = 0; i < points.size(); ++i) {
    (void)sorter::scenario::DescribeSweepPoint(points[i]);
    if (i < static_cast<size_t>(kConvertedPoints)) Convert(sorter::scenario::SweepChildScenario(scenario, points[i]), depth + 1);
  }
}

void Convert(const v1::Scenario& scenario, int depth) {
  std::string error;
  switch (scenario.run_case()) {
    case v1::Scenario::kAdjustment: {
      sorter::engine::AdjustmentStudyConfig config;
      if (!w::ToAdjustmentStudyConfig(scenario, &config, &error)) return ConversionRefused("adjustment", error, scenario);
      (void)w::FromAdjustmentStudyConfig(config, scenario);
      return;
    }
    case v1::Scenario::kTransport: {
      sorter::engine::dem::TransportStudyConfig config;
      if (!w::ToTransportStudyConfig(scenario, &config, &error)) return ConversionRefused("transport", error, scenario);
      (void)w::FromTransportStudyConfig(config, scenario);
      return;
    }
    case v1::Scenario::kScene: {
      sorter::engine::dem::SceneRunConfig config;
      if (!w::ToSceneRunConfig(scenario, &config, &error)) return ConversionRefused("scene", error, scenario);
      (void)w::FromSceneRunConfig(config, scenario);
      return;
    }
    case v1::Scenario::kSortingRun: {
      sorter::engine::sorting::SortingRunConfig config;
      if (!w::ToSortingRunConfig(scenario, &config, &error)) return ConversionRefused("sorting", error, scenario);
      (void)w::FromSortingRunConfig(config, scenario);
      return;
    }
    case v1::Scenario::kStaticRepose: {
      sorter::engine::dem::StaticReposeConfig config;
      if (!w::ToStaticReposeConfig(scenario, &config, &error)) return ConversionRefused("static_repose", error, scenario);
      CheckEngine("static_repose", &sorter::engine::dem::ValidateStaticRepose, config, scenario);
      (void)w::FromStaticReposeConfig(config, scenario);
      return;
    }
    case v1::Scenario::kRotatingDrum: {
      sorter::engine::dem::RotatingDrumConfig config;
      if (!w::ToRotatingDrumConfig(scenario, &config, &error)) return ConversionRefused("rotating_drum", error, scenario);
      CheckEngine("rotating_drum", &sorter::engine::dem::ValidateRotatingDrum, config, scenario);
      (void)w::FromRotatingDrumConfig(config, scenario);
      return;
    }
    case v1::Scenario::kPlateImpact: {
      sorter::engine::dem::PlateImpactConfig config;
      if (!w::ToPlateImpactConfig(scenario, &config, &error)) return ConversionRefused("plate_impact", error, scenario);
      CheckEngine("plate_impact", &sorter::engine::dem::ValidatePlateImpact, config, scenario);
      (void)w::FromPlateImpactConfig(config, scenario);
      return;
    }
    case v1::Scenario::kCalibration: {
      w::CalibrationJobConfig config;
      if (!w::ToCalibrationJobConfig(scenario, &config, &error)) return ConversionRefused("calibration", error, scenario);
      (void)w::FromCalibrationJobConfig(config, scenario);
      return;
    }
    case v1::Scenario::kConvergence: {
      sorter::engine::convergence::ConvergenceConfig config;
      if (!w::ToConvergenceConfig(scenario, &config, &error)) return ConversionRefused("convergence", error, scenario);
      (void)w::FromConvergenceConfig(config, scenario);
      return;
    }
    case v1::Scenario::kSweep: return ConvertSweep(scenario, depth);
    case v1::Scenario::RUN_NOT_SET: return;
  }
}

void CheckRequest(const v1::CreateJobRequest& request) {
  const Status s = sorter::scenario::ValidateCreateJobRequest(request);
  if (!s.ok()) {
    if (s.code() != Status::Code::kInvalidArgument) Finding("a rejection that is not INVALID_ARGUMENT: " + s.ToString(), request);
    if (s.message().empty()) Finding("a rejection without a message", request);
    if (!NamesAField(s.message())) Finding("a rejection that names no field: " + s.message(), request);
    return;
  }
  (void)sorter::scenario::RunKindOf(request.spec().scenario());
  Convert(request.spec().scenario(), 0);
  // The cost estimate of every accepted scenario: a number for each unit (finite, >= 0), or
  // a refusal that names a field; never a crash (the server calls it on every create).
  if (request.spec().scenario().has_sweep() &&
      sorter::scenario::AxesOf(request.spec().scenario().sweep()).Points() > kMaxExpandedPoints) {
    return;
  }
  // The server's one call (scenario/compile.h): checked again, compiled, priced.
  sorter::scenario::CompiledScenario compiled;
  const Status c = sorter::scenario::CompileCreateJobRequest(request, sorter::scenario::AssetPolicy{}, &compiled);
  if (!c.ok()) {
    if (!NamesAField(c.message())) Finding("a cost refusal that names no field: " + c.message(), request);
    return;
  }
  if (compiled.kind == nullptr || sorter::scenario::RunKindOf(request.spec().scenario()) != compiled.kind->name) {
    Finding("compiled to another run kind than the scenario's", request);
  }
  const sorter::scenario::JobCost& cost = compiled.cost;
  const double units[] = {cost.sphere_steps, cost.flight_steps, cost.simulated_seconds,
                          static_cast<double>(cost.peak_particles), static_cast<double>(cost.output_bytes)};
  for (double u : units) {
    if (!(u >= 0.0) || !std::isfinite(u)) Finding("a cost that is not a finite number >= 0: " + cost.ToString(), request);
  }
}

void CheckScenario(const v1::Scenario& scenario) {
  v1::CreateJobRequest request;
  request.set_request_id("fuzz");
  *request.mutable_spec()->mutable_scenario() = scenario;
  CheckRequest(request);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // Parse failures of invalid input are expected; protobuf would log each one.
  google::protobuf::SetLogHandler(nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  {
    v1::Scenario scenario;
    if (google::protobuf::util::JsonStringToMessage(bytes, &scenario).ok()) CheckScenario(scenario);
  }
  {
    v1::JobSpec spec;
    if (bytes.find("\"scenario\"") != std::string::npos &&
        google::protobuf::util::JsonStringToMessage(bytes, &spec).ok()) {
      v1::CreateJobRequest request;
      *request.mutable_spec() = spec;
      CheckRequest(request);
    }
  }
  {
    v1::Scenario scenario;
    if (scenario.ParseFromString(bytes)) CheckScenario(scenario);
  }
  {
    v1::CreateJobRequest request;
    if (request.ParseFromString(bytes)) CheckRequest(request);
  }
  return 0;
}
