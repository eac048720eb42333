// sorter-sim: runs a scenario with the engine offline (no server) and writes the same
// HDF5 result file a job would; prints a JSON summary (sorter.v1.Results) on stdout and
// progress on stderr.
#include <CLI/CLI.hpp>
#include <google/protobuf/util/json_util.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "engine/core/build_info.h"
#include "sorter/v1/job.pb.h"
#include "worker/job_runner.h"

namespace {

class StderrProgress : public sorter::engine::RunObserver {
 public:
  explicit StderrProgress(bool quiet) : quiet_(quiet), tty_(isatty(2)) {}
  void OnProgress(const sorter::engine::RunProgress& p) override {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(200) && p.fraction < 1.0) return;
    last_ = now;
    std::fprintf(stderr, tty_ ? "\r%5.1f%%  %-60.60s" : "%5.1f%%  %s\n", 100.0 * p.fraction, p.detail.c_str());
  }
  ~StderrProgress() override {
    if (!quiet_ && tty_) std::fprintf(stderr, "\n");
  }

 private:
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sorter-sim: run a sorter scenario offline"};
  app.set_version_flag("--version", sorter::engine::VersionLine("sorter-sim"));
  app.require_subcommand(1);
  CLI::App* run = app.add_subcommand("run", "run SCENARIO.json and write FILE.h5");
  std::string scenario_path, out_path;
  int threads = 0;
  bool quiet = false;
  run->add_option("scenario", scenario_path, "scenario JSON (sorter.v1.Scenario or JobSpec)")->required();
  run->add_option("--out", out_path, "result file to write")->required();
  run->add_option("--threads", threads, "engine threads (0 = all cores)")->check(CLI::Range(0, 256));
  run->add_flag("--quiet", quiet, "no progress on stderr");
  CLI11_PARSE(app, argc, argv);

  std::ifstream in(scenario_path);
  if (!in) {
    std::fprintf(stderr, "sorter-sim: cannot read %s\n", scenario_path.c_str());
    return 2;
  }
  std::stringstream text;
  text << in.rdbuf();
  sorter::v1::Scenario scenario;
  sorter::v1::JobSpec spec;
  google::protobuf::util::JsonParseOptions options;
  auto parsed = google::protobuf::util::JsonStringToMessage(text.str(), &scenario, options);
  if (!parsed.ok()) {
    // A JobSpec file wraps the scenario.
    if (google::protobuf::util::JsonStringToMessage(text.str(), &spec, options).ok() && spec.has_scenario()) {
      scenario = spec.scenario();
    } else {
      std::fprintf(stderr, "sorter-sim: %s: %s\n", scenario_path.c_str(), std::string(parsed.message()).c_str());
      return 2;
    }
  }

  StderrProgress progress(quiet);
  sorter::v1::Results results;
  // Offline, the scenario's files are the user's own (scenario/asset_policy.h).
  sorter::worker::RunRequest request{"offline", out_path, threads};
  request.assets = sorter::scenario::AssetPolicy::LocalFiles();
  request.scenario_path = "scenario";
  const sorter::Status status = sorter::worker::RunScenario(scenario, request, progress, &results);
  if (!status.ok()) {
    std::fprintf(stderr, "\nsorter-sim: %s\n", status.ToString().c_str());
    return status.code() == sorter::Status::Code::kInvalidArgument ? 2 : 1;
  }
  std::string json;
  google::protobuf::util::JsonPrintOptions print;
  print.add_whitespace = true;
  (void)google::protobuf::util::MessageToJsonString(results, &json, print);
  std::printf("%s", json.c_str());
  return 0;
}
