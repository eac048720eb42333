#include "clients/loadgen/watch_bench.h"

#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "clients/loadgen/load_channel.h"
#include "sorter/v1/sorter_service.grpc.pb.h"

namespace sorter::loadgen {
namespace {

using Clock = std::chrono::steady_clock;

int64_t SystemMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

int64_t Micros(const google::protobuf::Timestamp& t) { return t.seconds() * 1000000 + t.nanos() / 1000; }

bool Terminal(v1::JobState s) {
  // SUCCEEDED, FAILED, CANCELLED, and any state numbered after them (e.g. a dead-letter
  // state) are final.
  return s >= v1::JOB_STATE_SUCCEEDED;
}

struct WatcherTally {
  std::vector<int64_t> lateness_us;
  int64_t early = 0;
  bool ok = false;
  bool terminal = false;
  v1::JobState last_state = v1::JOB_STATE_UNSPECIFIED;
  double attach_ms = 0;
  std::string error;
};

}  // namespace

bool RunWatchBench(const WatchBenchOptions& options, WatchBenchResult* result, std::string* error) {
  const int n_channels = std::max(1, std::min(options.channels, options.watchers));
  std::vector<std::unique_ptr<v1::SorterService::Stub>> stubs;
  for (int i = 0; i < n_channels; ++i) {
    std::shared_ptr<grpc::Channel> channel;
    if (!MakeLoadChannel(options.channel, &channel, error)) return false;
    if (!WaitConnected(channel.get(), 10, error)) return false;
    stubs.push_back(v1::SorterService::NewStub(channel));
  }

  std::string job_id = options.job_id;
  if (job_id.empty()) {
    v1::CreateJobRequest req;
    *req.mutable_spec() = options.spec;
    // A seed of its own, so that a server with a result cache runs the job rather than
    // answering it from an earlier identical one (the watchers would see no updates).
    if (options.fresh_seed) {
      req.mutable_spec()->mutable_scenario()->set_seed(
          static_cast<uint64_t>(std::chrono::system_clock::now().time_since_epoch().count()) % 1000000007u + 1);
    }
    req.set_request_id(options.request_id);
    v1::Job job;
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    const grpc::Status s = stubs[0]->CreateJob(&ctx, req, &job);
    if (!s.ok()) {
      *error = "CreateJob of the watched job: " + s.error_message();
      return false;
    }
    job_id = job.id();
  }

  std::vector<WatcherTally> tallies(static_cast<size_t>(options.watchers));
  const Clock::time_point start = Clock::now();
  std::vector<std::thread> threads;
  threads.reserve(tallies.size());
  for (int i = 0; i < options.watchers; ++i) {
    threads.emplace_back([&, i] {
      WatcherTally& t = tallies[static_cast<size_t>(i)];
      v1::WatchJobRequest req;
      req.set_id(job_id);
      grpc::ClientContext ctx;
      ctx.set_deadline(std::chrono::system_clock::now() +
                       std::chrono::microseconds(static_cast<int64_t>(options.timeout_seconds * 1e6)));
      const Clock::time_point opened = Clock::now();
      auto reader = stubs[static_cast<size_t>(i % n_channels)]->WatchJob(&ctx, req);
      v1::Job job;
      bool first = true;
      while (reader->Read(&job)) {
        const int64_t received = SystemMicros();
        if (first) {
          t.attach_ms = std::chrono::duration<double, std::milli>(Clock::now() - opened).count();
          first = false;
        } else {
          const int64_t late = received - Micros(job.update_time());
          if (late < 0) ++t.early;
          t.lateness_us.push_back(std::max<int64_t>(0, late));
        }
        t.last_state = job.state();
      }
      const grpc::Status s = reader->Finish();
      t.ok = s.ok();
      if (!s.ok()) t.error = s.error_message();
      t.terminal = Terminal(t.last_state);
    });
  }
  for (std::thread& t : threads) t.join();

  *result = WatchBenchResult{};
  result->job_id = job_id;
  result->watchers = options.watchers;
  result->elapsed_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  std::vector<int64_t> all;
  result->min_updates = tallies.empty() ? 0 : static_cast<int64_t>(tallies[0].lateness_us.size());
  for (const WatcherTally& t : tallies) {
    const auto count = static_cast<int64_t>(t.lateness_us.size());
    result->updates += count;
    result->min_updates = std::min(result->min_updates, count);
    result->max_updates = std::max(result->max_updates, count);
    result->early += t.early;
    result->attach_ms_max = std::max(result->attach_ms_max, t.attach_ms);
    if (t.ok) ++result->streams_ok;
    if (t.terminal) ++result->saw_terminal;
    if (result->first_error.empty() && !t.error.empty()) result->first_error = t.error;
    all.insert(all.end(), t.lateness_us.begin(), t.lateness_us.end());
  }
  if (!tallies.empty()) result->final_state = v1::JobState_Name(tallies[0].last_state);
  result->lateness = Summarize(std::move(all));
  return true;
}

}  // namespace sorter::loadgen
