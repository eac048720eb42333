// Checkpoint and resume end to end (docs/checkpoints.md), on real processes over loopback:
// sorterd without local workers and a short lease; worker A, a separate sorter-worker
// process checkpointing every half second, runs a sorting scenario of several seconds; once
// the server holds a checkpoint from after the warm-up (valves firing, arrangement
// optimised) and the job is well short of done, A is killed with SIGKILL. Its lease lapses,
// worker B leases attempt 2, downloads the checkpoint and resumes from it: the job succeeds
// with attempts == 2, B's log says where it resumed, B's progress starts there rather than
// at zero, and its result equals, bit for bit in every table and the nozzle log, the
// uninterrupted run of the same scenario by sorter-sim (only provenance and the wall-clock
// fields differ). The finished job's checkpoint is deleted.
#include <google/protobuf/util/json_util.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "server_process.h"
#include "sorter/v1/sorter_service.grpc.pb.h"
#include "storage/checkpoint_file.h"
#include "storage/nozzle_log_file.h"
#include "storage/result_tables.h"

namespace sorter::testing {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kDuration = 1.8;       // s simulated: small_sorting.json's 1.2 s stretched, so there is time to kill
constexpr double kResumeAfter = 0.7;    // s: a checkpoint past the 0.5 s warm-up, valves already firing

v1::Job GetJob(v1::SorterService::Stub* stub, const std::string& id) {
  v1::GetJobRequest req;
  req.set_id(id);
  grpc::ClientContext ctx;
  v1::Job job;
  const grpc::Status s = stub->GetJob(&ctx, req, &job);
  EXPECT_TRUE(s.ok()) << s.error_message();
  return job;
}

bool Terminal(const v1::Job& j) {
  return j.state() == v1::JOB_STATE_SUCCEEDED || j.state() == v1::JOB_STATE_FAILED ||
         j.state() == v1::JOB_STATE_CANCELLED;
}

// The number after `key=` in the last line of `log` holding `event`; NaN when absent.
double LoggedNumber(const std::string& log, const std::string& event, const std::string& key) {
  const size_t line = log.rfind(" " + event + " ");
  if (line == std::string::npos) return std::nan("");
  const size_t end = log.find('\n', line);
  const std::string text = log.substr(line, end == std::string::npos ? std::string::npos : end - line);
  const size_t at = text.find(" " + key + "=");
  if (at == std::string::npos) return std::nan("");
  return std::strtod(text.c_str() + at + key.size() + 2, nullptr);
}

// What must be equal: the results without provenance, file names, and the fields that are
// wall-clock measurements of the attempt that ran (not results of the simulation).
v1::Results Comparable(v1::Results r) {
  r.clear_provenance();
  r.clear_job();
  r.clear_result_file();
  r.clear_result_path();
  v1::SortingResult* s = r.mutable_sorting();
  for (v1::SortingSummaryRow& row : *s->mutable_summary()) {
    row.clear_wall_time_seconds();
    row.clear_sphere_steps_per_second();
    row.clear_fluid_seconds();
    // The step profile's counters belong to the attempt, like its wall time.
    row.clear_peak_clumps();
    row.clear_peak_spheres();
    row.clear_neighbour_rebuilds();
  }
  s->clear_step_profile();
  s->mutable_error_budget()->clear_wall_time_seconds();
  return r;
}

// Bit for bit (serialized doubles are their bits: NaN equals NaN, -0 differs from +0), each
// table on its own so that a failure names it.
void ExpectSameResults(const v1::Results& reference_in, const v1::Results& resumed_in) {
  const v1::Results reference = Comparable(reference_in), resumed = Comparable(resumed_in);
  const v1::SortingResult &a = reference.sorting(), &b = resumed.sorting();
  auto same_rows = [](const auto& x, const auto& y, const char* table) {
    ASSERT_EQ(x.size(), y.size()) << table;
    for (int k = 0; k < x.size(); ++k) {
      EXPECT_EQ(x[k].SerializeAsString(), y[k].SerializeAsString())
          << table << " row " << k << ":\n" << x[k].DebugString() << "vs\n" << y[k].DebugString();
    }
  };
  same_rows(a.summary(), b.summary(), "summary");
  same_rows(a.rates(), b.rates(), "rates");
  same_rows(a.rate_series(), b.rate_series(), "rate_series");
  same_rows(a.fates(), b.fates(), "fates");
  EXPECT_EQ(a.error_budget().SerializeAsString(), b.error_budget().SerializeAsString())
      << a.error_budget().DebugString() << "vs\n" << b.error_budget().DebugString();
  EXPECT_EQ(a.nozzle_log_rows(), b.nozzle_log_rows());
  // And everything else the message holds (warnings, tables added later).
  EXPECT_EQ(reference.SerializeAsString(), resumed.SerializeAsString());
}

void ReadNozzleLog(const std::string& path, storage::NozzleLogRows* rows) {
  storage::NozzleLogReader reader;
  ASSERT_TRUE(reader.Open(path).ok()) << path;
  int64_t next = 0;
  ASSERT_TRUE(reader.Read(0, static_cast<int>(reader.rows()), -1, rows, &next).ok());
  ASSERT_EQ(rows->size(), reader.rows());
}

std::vector<std::string> WorkerArgs(const std::string& address, const std::string& id, const std::string& scratch) {
  return {SORTER_WORKER_PATH,      "--server", address, "--worker-id", id, "--threads", "1", "--scratch", scratch,
          "--checkpoint-seconds", "0.5"};
}

TEST(EndToEndCheckpoint, KilledWorkerResumesOnAnotherWorkerWithTheUninterruptedResult) {
  const std::string dir = MakeTempDir("sorter-e2e-checkpoint");
  ASSERT_FALSE(dir.empty());
  v1::Scenario scenario;
  {
    std::ifstream in(std::string(SORTER_SCENARIO_DIR) + "/small_sorting.json");
    std::stringstream text;
    text << in.rdbuf();
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(text.str(), &scenario).ok());
    scenario.mutable_sorting_run()->set_duration(kDuration);
    std::string json;
    ASSERT_TRUE(google::protobuf::util::MessageToJsonString(scenario, &json).ok());
    std::ofstream(dir + "/scenario.json") << json;
  }

  // The reference: the same scenario uninterrupted, offline (no server, no result cache).
  std::string out;
  ASSERT_EQ(RunCommand({SORTER_SIM_PATH, "run", dir + "/scenario.json", "--out", dir + "/reference.h5", "--threads",
                        "1", "--quiet"},
                       &out),
            0)
      << out;
  v1::Results reference;
  ASSERT_TRUE(storage::ReadResultFile(dir + "/reference.h5", &reference).ok());
  ASSERT_GT(reference.sorting().nozzle_log_rows(), 0);

  // The server: no local workers, a short lease; no retry backoff where the build has one.
  ServerProcess server;
  server.set_lease_seconds(2);
  std::string help;
  RunCommand({SORTERD_PATH, "--help"}, &help);
  if (help.find("--retry-backoff-seconds") != std::string::npos) server.set_extra_args({"--retry-backoff-seconds", "0"});
  const std::string data = dir + "/data";
  std::string error;
  ASSERT_TRUE(server.Start(data, 0, &error)) << error;
  auto stub = v1::SorterService::NewStub(grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials()));

  ChildProcess a;
  ASSERT_TRUE(a.Start(WorkerArgs(server.address(), "worker-a", dir + "/scratch-a"), dir + "/worker-a.log", &error))
      << error;
  v1::CreateJobRequest create;
  *create.mutable_spec()->mutable_scenario() = scenario;
  create.set_skip_cache(true);
  v1::Job job;
  {
    grpc::ClientContext ctx;
    const grpc::Status s = stub->CreateJob(&ctx, create, &job);
    ASSERT_TRUE(s.ok()) << s.error_message();
  }
  const std::string checkpoint = data + "/checkpoints/" + job.id() + ".h5";

  // A checkpoint from after the warm-up while the run is well short of done; then kill A.
  storage::CheckpointInfo info;
  v1::Job running;
  const auto until = Clock::now() + std::chrono::seconds(240);
  bool ready = false;
  while (!ready && Clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    running = GetJob(stub.get(), job.id());
    ASSERT_FALSE(Terminal(running)) << "the job ended before it could be interrupted; A's log:\n" << a.ReadLog();
    ready = storage::ReadCheckpointInfo(checkpoint, &info).ok() && info.simulated_time >= kResumeAfter;
  }
  ASSERT_TRUE(ready) << "no checkpoint past t = " << kResumeAfter << " s; A's log:\n" << a.ReadLog();
  a.Signal(SIGKILL);
  ASSERT_EQ(a.Wait(10), 128 + SIGKILL);
  running = GetJob(stub.get(), job.id());
  ASSERT_EQ(running.state(), v1::JOB_STATE_RUNNING);
  ASSERT_EQ(running.attempts(), 1);
  const double killed_at_fraction = running.progress().fraction();
  EXPECT_LT(killed_at_fraction, 0.9) << "killed mid-run";
  EXPECT_GE(info.attempt, 1);
  EXPECT_EQ(info.job_id, job.id());

  // B takes the job over once A's lease lapsed, from the checkpoint.
  ChildProcess b;
  ASSERT_TRUE(b.Start(WorkerArgs(server.address(), "worker-b", dir + "/scratch-b"), dir + "/worker-b.log", &error))
      << error;
  double first_fraction_of_b = -1.0;
  v1::Job done = GetJob(stub.get(), job.id());
  const auto end_by = Clock::now() + std::chrono::seconds(300);
  while (!Terminal(done) && Clock::now() < end_by) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    done = GetJob(stub.get(), job.id());
    if (done.attempts() == 2 && first_fraction_of_b < 0.0 && done.progress().fraction() > 0.0) {
      first_fraction_of_b = done.progress().fraction();
    }
  }
  const std::string log_b = b.ReadLog();
  ASSERT_EQ(done.state(), v1::JOB_STATE_SUCCEEDED) << done.error().message() << "\nB's log:\n" << log_b;
  EXPECT_EQ(done.attempts(), 2);

  // Resumed, not rerun: B says where, did fewer steps, and its progress started there.
  EXPECT_NE(log_b.find(" checkpoint_downloaded "), std::string::npos) << log_b;
  EXPECT_NE(log_b.find("resumed=yes"), std::string::npos) << log_b;
  const double resumed_at = LoggedNumber(log_b, "job_run_finished", "resumed_at_s");
  const double resumed_step = LoggedNumber(log_b, "job_run_finished", "resumed_step");
  const double step_count = LoggedNumber(log_b, "job_run_finished", "step_count");
  // (The log prints 6 digits.)
  EXPECT_GE(resumed_at, info.simulated_time * (1 - 1e-5)) << "B resumed from the checkpoint seen before the kill, or a later one";
  EXPECT_GE(resumed_at, kResumeAfter) << log_b;
  EXPECT_GT(step_count, 0.0) << log_b;
  EXPECT_GE(resumed_step / step_count, kResumeAfter / kDuration - 1e-6) << "B ran only the rest of the steps";
  EXPECT_GE(first_fraction_of_b, resumed_step / step_count - 1e-9) << "B's progress starts at the checkpoint, not at 0";
  std::printf("checkpoint at t = %.4f s (attempt %d); killed at %.1f %%; B resumed at t = %.4f s (step %.0f of %.0f), "
              "first progress %.1f %%\n",
              info.simulated_time, info.attempt, 100 * killed_at_fraction, resumed_at, resumed_step, step_count,
              100 * first_fraction_of_b);

  // The result equals the uninterrupted run's.
  v1::Results served;
  {
    grpc::ClientContext ctx;
    v1::GetResultsRequest get;
    get.set_id(job.id());
    const grpc::Status s = stub->GetResults(&ctx, get, &served);
    ASSERT_TRUE(s.ok()) << s.error_message();
  }
  ASSERT_TRUE(served.has_sorting());
  v1::Results stored;
  ASSERT_TRUE(storage::ReadResultFile(served.result_path(), &stored).ok());
  ExpectSameResults(reference, stored);
  ExpectSameResults(reference, served);
  storage::NozzleLogRows log_reference, log_resumed;
  ASSERT_NO_FATAL_FAILURE(ReadNozzleLog(dir + "/reference.h5", &log_reference));
  ASSERT_NO_FATAL_FAILURE(ReadNozzleLog(served.result_path(), &log_resumed));
  ASSERT_EQ(log_reference.size(), log_resumed.size());
  for (int k = 0; k < log_reference.size(); ++k) {
    ASSERT_EQ(log_reference[k].SerializeAsString(), log_resumed[k].SerializeAsString()) << "nozzle log row " << k;
  }

  // A finished job's checkpoint is deleted.
  EXPECT_FALSE(std::filesystem::exists(checkpoint));
  b.Signal(SIGTERM);
  EXPECT_EQ(b.Wait(30), 0);
  EXPECT_EQ(server.Stop(), 0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sorter::testing
