#include "clients/loadgen/create_bench.h"

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "clients/loadgen/load_channel.h"
#include "sorter/v1/sorter_service.grpc.pb.h"

namespace sorter::loadgen {
namespace {

using Clock = std::chrono::steady_clock;

std::string CodeName(grpc::StatusCode code) {
  static const char* const kNames[] = {"OK", "CANCELLED", "UNKNOWN", "INVALID_ARGUMENT", "DEADLINE_EXCEEDED",
                                       "NOT_FOUND", "ALREADY_EXISTS", "PERMISSION_DENIED", "RESOURCE_EXHAUSTED",
                                       "FAILED_PRECONDITION", "ABORTED", "OUT_OF_RANGE", "UNIMPLEMENTED",
                                       "INTERNAL", "UNAVAILABLE", "DATA_LOSS", "UNAUTHENTICATED"};
  const int c = static_cast<int>(code);
  return c >= 0 && c < 17 ? kNames[c] : "CODE_" + std::to_string(c);
}

struct ClientTally {
  std::vector<int64_t> latency_us;
  std::vector<std::string> ids;
  std::map<std::string, int64_t> errors;
  std::string first_error;
  int64_t attempted = 0;
  Clock::time_point last_answer{};
};

}  // namespace

bool RunCreateBench(const CreateBenchOptions& options, CreateBenchResult* result, std::string* error) {
  const int n = options.clients;
  std::vector<std::unique_ptr<v1::SorterService::Stub>> stubs;
  for (int i = 0; i < n; ++i) {
    std::shared_ptr<grpc::Channel> channel;
    if (!MakeLoadChannel(options.channel, &channel, error)) return false;
    if (!WaitConnected(channel.get(), 10, error)) return false;
    stubs.push_back(v1::SorterService::NewStub(channel));
  }

  std::vector<ClientTally> tallies(static_cast<size_t>(n));
  std::atomic<int> ready{0};
  std::atomic<bool> go{false};
  Clock::time_point start{};
  const bool timed = options.creates_per_client <= 0;
  std::vector<std::thread> threads;
  for (int i = 0; i < n; ++i) {
    threads.emplace_back([&, i] {
      ClientTally& t = tallies[static_cast<size_t>(i)];
      v1::CreateJobRequest req;
      *req.mutable_spec() = options.spec;
      const std::string prefix = options.request_prefix + "-c" + std::to_string(i) + "-";
      ready.fetch_add(1);
      while (!go.load()) std::this_thread::yield();
      const Clock::time_point until =
          start + std::chrono::microseconds(static_cast<int64_t>(options.seconds * 1e6));
      for (int64_t k = 0; timed ? Clock::now() < until : k < options.creates_per_client; ++k) {
        req.set_request_id(prefix + std::to_string(k));
        v1::Job job;
        grpc::ClientContext ctx;
        ctx.set_deadline(std::chrono::system_clock::now() +
                         std::chrono::microseconds(static_cast<int64_t>(options.deadline_seconds * 1e6)));
        const Clock::time_point sent = Clock::now();
        const grpc::Status s = stubs[static_cast<size_t>(i)]->CreateJob(&ctx, req, &job);
        const Clock::time_point got = Clock::now();
        ++t.attempted;
        t.last_answer = got;
        if (s.ok()) {
          t.latency_us.push_back(std::chrono::duration_cast<std::chrono::microseconds>(got - sent).count());
          t.ids.push_back(job.id());
        } else {
          ++t.errors[CodeName(s.error_code())];
          if (t.first_error.empty()) t.first_error = CodeName(s.error_code()) + ": " + s.error_message();
        }
      }
    });
  }
  while (ready.load() < n) std::this_thread::yield();
  start = Clock::now();
  go.store(true);
  for (std::thread& t : threads) t.join();

  *result = CreateBenchResult{};
  result->clients = n;
  std::vector<int64_t> all;
  std::set<std::string> ids;
  Clock::time_point end = start;
  for (ClientTally& t : tallies) {
    result->attempted += t.attempted;
    result->acknowledged += static_cast<int64_t>(t.latency_us.size());
    all.insert(all.end(), t.latency_us.begin(), t.latency_us.end());
    ids.insert(t.ids.begin(), t.ids.end());
    for (const auto& [code, count] : t.errors) result->errors[code] += count;
    if (result->first_error.empty()) result->first_error = t.first_error;
    if (t.last_answer > end) end = t.last_answer;
  }
  result->distinct_ids = static_cast<int64_t>(ids.size());
  result->elapsed_seconds = std::chrono::duration<double>(end - start).count();
  result->per_second = result->elapsed_seconds > 0 ? result->acknowledged / result->elapsed_seconds : 0;
  result->latency = Summarize(std::move(all));
  return true;
}

}  // namespace sorter::loadgen
