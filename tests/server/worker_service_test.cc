// The worker protocol through the real WorkerService stub, with real result files.
#include "server/worker_service.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "storage/result_tables.h"
#include "tests/server/test_server.h"

namespace sorter::server {
namespace {

using namespace std::chrono_literals;
using test::MinimalSpec;
using test::TestServer;

v1::Results SmallResults() {
  v1::Results r;
  v1::Provenance* p = r.mutable_provenance();
  p->set_engine_version("0.1.0");
  p->set_git_commit("abcdef123456");
  p->set_seed(1);
  p->set_threads(2);
  p->set_wall_time_seconds(0.25);
  p->set_created_utc("2026-12-14T08:00:00Z");
  p->set_host("test-host");
  v1::AdjustmentResult* a = r.mutable_adjustment();
  for (double v : {1.1, 1.3}) {
    v1::AdjustmentRow* row = a->add_rows();
    row->set_material("brick");
    row->set_belt_velocity(v);
    row->set_particle_velocity(v * 0.95);
    row->set_delta_alpha_deg(-3.5);
    row->set_x_c(0.12 + v / 100);
    row->set_activation_duration(0.004);
    row->set_particle_count(6);
    row->set_hits_geometry(6);
    row->set_evaluations(12345);
  }
  a->mutable_work_precision()->set_material("brick");
  return r;
}

// Writes a real result file for `job_id` outside the results folder and returns its bytes.
std::string ResultFileBytes(const test::TempDir& dir, const std::string& job_id, const v1::Results& results) {
  const std::string path = dir.File("upload-" + job_id + ".h5");
  const Status s = storage::WriteResultFile(path, job_id, "adjustment", "{}", results);
  EXPECT_TRUE(s.ok()) << s.ToString();
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Streams `bytes` in chunks after a header announcing `announced` bytes.
grpc::Status Upload(TestServer& server, const std::string& job_id, const std::string& token, const std::string& bytes,
                    uint64_t announced, size_t chunk = 4096) {
  grpc::ClientContext ctx;
  v1::CompleteJobResponse resp;
  auto writer = server.worker().CompleteJob(&ctx, &resp);
  v1::CompleteJobChunk header;
  header.mutable_header()->set_worker_id("w1");
  header.mutable_header()->set_job_id(job_id);
  header.mutable_header()->set_lease_token(token);
  header.mutable_header()->set_file_size(announced);
  if (writer->Write(header)) {
    for (size_t off = 0; off < bytes.size(); off += chunk) {
      v1::CompleteJobChunk data;
      data.set_data(bytes.substr(off, chunk));
      if (!writer->Write(data)) break;  // the server ended the call early
    }
  }
  writer->WritesDone();
  return writer->Finish();
}

struct Leased {
  v1::Job job;
  std::string token;
};

Leased CreateAndLease(TestServer& server) {
  const v1::Job created = server.Create(MinimalSpec());
  v1::LeaseJobResponse lease;
  const grpc::Status s = server.Lease("w1", &lease);
  EXPECT_TRUE(s.ok()) << s.error_message();
  EXPECT_TRUE(lease.leased());
  EXPECT_EQ(lease.job().id(), created.id());
  return {lease.job(), lease.lease_token()};
}

grpc::Status Heartbeat(TestServer& server, const Leased& l, v1::JobStage stage, double fraction,
                       v1::HeartbeatResponse* resp) {
  grpc::ClientContext ctx;
  v1::HeartbeatRequest req;
  req.set_worker_id("w1");
  req.set_job_id(l.job.id());
  req.set_lease_token(l.token);
  req.set_stage(stage);
  req.mutable_progress()->set_fraction(fraction);
  req.mutable_progress()->set_detail("brick v=1.30 m/s O.2 gen 12");
  req.mutable_progress()->set_step_index(1);
  req.mutable_progress()->set_step_count(4);
  req.mutable_progress()->set_eta_seconds(3.5);
  return server.worker().Heartbeat(&ctx, req, resp);
}

v1::Job GetJob(TestServer& server, const std::string& id) {
  v1::Job job;
  const grpc::Status s = server.Get(id, &job);
  EXPECT_TRUE(s.ok()) << s.error_message();
  return job;
}

// Collects a WatchJob stream on its own thread.
class Watcher {
 public:
  Watcher(TestServer& server, const std::string& id) {
    v1::WatchJobRequest req;
    req.set_id(id);
    reader_ = server.sorter().WatchJob(&ctx_, req);
    thread_ = std::thread([this] {
      v1::Job job;
      while (reader_->Read(&job)) {
        std::lock_guard lock(mu_);
        updates_.push_back(job);
        cv_.notify_all();
      }
      std::lock_guard lock(mu_);
      status_ = reader_->Finish();
      done_ = true;
      cv_.notify_all();
    });
  }
  ~Watcher() {
    ctx_.TryCancel();
    thread_.join();
  }

  // Waits until some update satisfies `pred`.
  template <class Pred>
  bool WaitFor(Pred pred, std::chrono::milliseconds timeout = 10s) {
    std::unique_lock lock(mu_);
    return cv_.wait_for(lock, timeout, [&] {
      for (const v1::Job& j : updates_) {
        if (pred(j)) return true;
      }
      return done_;
    }) && std::any_of(updates_.begin(), updates_.end(), pred);
  }
  bool WaitDone(std::chrono::milliseconds timeout = 10s) {
    std::unique_lock lock(mu_);
    return cv_.wait_for(lock, timeout, [&] { return done_; });
  }
  std::vector<v1::Job> updates() {
    std::lock_guard lock(mu_);
    return updates_;
  }
  grpc::Status status() {
    std::lock_guard lock(mu_);
    return status_;
  }

 private:
  grpc::ClientContext ctx_;
  std::unique_ptr<grpc::ClientReader<v1::Job>> reader_;
  std::thread thread_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::vector<v1::Job> updates_;
  grpc::Status status_;
  bool done_ = false;
};

TEST(WorkerService, NothingQueuedIsNotLeased) {
  TestServer server;
  v1::LeaseJobResponse lease;
  ASSERT_GRPC_OK(server.Lease("w1", &lease));
  EXPECT_FALSE(lease.leased());
  EXPECT_DOUBLE_EQ(lease.lease_seconds(), 10.0);
  grpc::ClientContext ctx;
  v1::LeaseJobRequest req;  // no worker id
  EXPECT_EQ(server.worker().LeaseJob(&ctx, req, &lease).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
}

TEST(WorkerService, UnreadableJobIsFailedNotHandedOut) {
  TestServer server;
  storage::NewJob bad;
  bad.tenant = "local";
  bad.kind = "adjustment";
  bad.spec = "\xff\xff\xff";  // not a JobSpec
  storage::JobRecord record;
  bool created = false;
  ASSERT_OK(server.store()->Create(bad, 1, &record, &created));
  const v1::Job good = server.Create(MinimalSpec());
  v1::LeaseJobResponse lease;
  ASSERT_GRPC_OK(server.Lease("w1", &lease));
  ASSERT_TRUE(lease.leased());
  EXPECT_EQ(lease.job().id(), good.id());
  storage::JobRecord failed;
  ASSERT_OK(server.store()->GetById(record.id, &failed));
  EXPECT_EQ(failed.state, storage::JobState::kFailed);
  EXPECT_EQ(failed.error_code, static_cast<int>(Status::Code::kCorruption));
}

TEST(WorkerService, FullFlowWithWatcher) {
  TestServer server;
  const Leased l = CreateAndLease(server);
  EXPECT_EQ(l.job.state(), v1::JOB_STATE_RUNNING);
  EXPECT_EQ(l.job.stage(), v1::JOB_STAGE_PREPARING);
  EXPECT_EQ(l.job.attempts(), 1);
  EXPECT_FALSE(l.token.empty());
  EXPECT_EQ(l.job.spec().scenario().materials(0).name(), "brick");

  Watcher watcher(server, l.job.id());
  ASSERT_TRUE(watcher.WaitFor([](const v1::Job& j) { return j.state() == v1::JOB_STATE_RUNNING; }));

  v1::HeartbeatResponse hb;
  ASSERT_GRPC_OK(Heartbeat(server, l, v1::JOB_STAGE_SIMULATING, 0.5, &hb));
  EXPECT_FALSE(hb.cancel_requested());
  EXPECT_DOUBLE_EQ(hb.lease_seconds(), 10.0);
  ASSERT_TRUE(watcher.WaitFor([](const v1::Job& j) {
    return j.stage() == v1::JOB_STAGE_SIMULATING && j.progress().fraction() == 0.5 &&
           j.progress().detail() == "brick v=1.30 m/s O.2 gen 12";
  }));

  const v1::Results results = SmallResults();
  const std::string bytes = ResultFileBytes(server.dir(), l.job.id(), results);
  ASSERT_GT(bytes.size(), 4096u);  // more than one chunk
  ASSERT_GRPC_OK(Upload(server, l.job.id(), l.token, bytes, bytes.size()));

  ASSERT_TRUE(watcher.WaitDone());
  ASSERT_GRPC_OK(watcher.status());
  const std::vector<v1::Job> updates = watcher.updates();
  ASSERT_FALSE(updates.empty());
  EXPECT_EQ(updates.back().state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(updates.back().stage(), v1::JOB_STAGE_DONE);
  for (size_t i = 0; i + 1 < updates.size(); ++i) EXPECT_NE(updates[i].state(), v1::JOB_STATE_SUCCEEDED);

  const v1::Job done = GetJob(server, l.job.id());
  EXPECT_EQ(done.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(done.result_file(), l.job.id() + "-a1.h5");
  EXPECT_EQ(done.progress().fraction(), 1.0);
  EXPECT_EQ(server.ResultFiles(), std::vector<std::string>{done.result_file()});

  grpc::ClientContext ctx;
  v1::GetResultsRequest req;
  req.set_id(l.job.id());
  v1::Results got;
  ASSERT_GRPC_OK(server.sorter().GetResults(&ctx, req, &got));
  EXPECT_EQ(got.job(), "jobs/" + l.job.id());
  EXPECT_EQ(got.result_file(), done.result_file());
  EXPECT_TRUE(std::filesystem::path(got.result_path()).is_absolute()) << got.result_path();
  EXPECT_TRUE(std::filesystem::exists(got.result_path()));
  EXPECT_EQ(got.provenance().host(), "test-host");
  ASSERT_EQ(got.adjustment().rows_size(), 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(got.adjustment().rows(i).SerializeAsString(), results.adjustment().rows(i).SerializeAsString())
        << got.adjustment().rows(i).DebugString();
  }

  // The lease is over: a late heartbeat is refused.
  EXPECT_EQ(Heartbeat(server, l, v1::JOB_STAGE_SIMULATING, 0.9, &hb).error_code(),
            grpc::StatusCode::FAILED_PRECONDITION);
}

TEST(WorkerService, CompleteWithStaleTokenIsRefusedAndLeavesNoFile) {
  TestServer server;
  const Leased l = CreateAndLease(server);
  const std::string bytes = ResultFileBytes(server.dir(), l.job.id(), SmallResults());
  const grpc::Status s = Upload(server, l.job.id(), "0123456789abcdef0123456789abcdef", bytes, bytes.size());
  EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << s.error_message();
  EXPECT_TRUE(server.ResultFiles().empty());
  EXPECT_EQ(GetJob(server, l.job.id()).state(), v1::JOB_STATE_RUNNING);
}

// A full results folder is transient: the job goes back to the queue with backoff (its
// failed-run count up by one) instead of failing for good, and the worker is told
// UNAVAILABLE. The upload's temporary file is made a link to /dev/full, whose writes fail
// with ENOSPC as a full disk's do.
TEST(WorkerService, AFullResultsFolderRetriesTheJobInsteadOfFailingIt) {
  TestServer server;
  const Leased l = CreateAndLease(server);
  const std::string tmp = server.results_dir() + "/" + l.job.id() + "-a" + std::to_string(l.job.attempts()) + ".h5.tmp";
  std::filesystem::create_symlink("/dev/full", tmp);
  const std::string bytes = ResultFileBytes(server.dir(), l.job.id(), SmallResults());
  const grpc::Status s = Upload(server, l.job.id(), l.token, bytes, bytes.size());
  EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAVAILABLE) << s.error_message();
  EXPECT_NE(s.error_message().find("No space left on device"), std::string::npos) << s.error_message();
  const v1::Job after = GetJob(server, l.job.id());
  EXPECT_EQ(after.state(), v1::JOB_STATE_QUEUED) << after.error().message();
  EXPECT_EQ(after.failed_run_attempts(), 1);
  EXPECT_NE(after.error().message().find("the folder is full; retried with backoff"), std::string::npos)
      << after.error().message();
}

TEST(WorkerService, GarbageUploadIsInvalidArgumentAndLeavesNoFile) {
  TestServer server;
  const Leased l = CreateAndLease(server);
  const std::string garbage(10000, 'x');
  const grpc::Status s = Upload(server, l.job.id(), l.token, garbage, garbage.size());
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
  EXPECT_NE(s.error_message().find("not a readable result file"), std::string::npos) << s.error_message();
  EXPECT_TRUE(server.ResultFiles().empty());
  // The lease still holds: the worker can upload the right file.
  EXPECT_EQ(GetJob(server, l.job.id()).state(), v1::JOB_STATE_RUNNING);
  const std::string bytes = ResultFileBytes(server.dir(), l.job.id(), SmallResults());
  ASSERT_GRPC_OK(Upload(server, l.job.id(), l.token, bytes, bytes.size()));
  EXPECT_EQ(GetJob(server, l.job.id()).state(), v1::JOB_STATE_SUCCEEDED);
}

TEST(WorkerService, UploadOfAnotherJobsFileIsRefused) {
  TestServer server;
  const Leased l = CreateAndLease(server);
  const std::string bytes = ResultFileBytes(server.dir(), "j00000000000000ff", SmallResults());
  const grpc::Status s = Upload(server, l.job.id(), l.token, bytes, bytes.size());
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
  EXPECT_TRUE(server.ResultFiles().empty());
}

TEST(WorkerService, UploadMustMatchTheAnnouncedSize) {
  TestServer server;
  const Leased l = CreateAndLease(server);
  const std::string bytes = ResultFileBytes(server.dir(), l.job.id(), SmallResults());
  grpc::Status s = Upload(server, l.job.id(), l.token, bytes, bytes.size() - 1);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("exceeds the announced file_size"), std::string::npos) << s.error_message();
  s = Upload(server, l.job.id(), l.token, bytes, bytes.size() + 1);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("upload ended after"), std::string::npos) << s.error_message();
  s = Upload(server, l.job.id(), l.token, "", 0);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("file_size"), std::string::npos) << s.error_message();
  s = Upload(server, l.job.id(), l.token, "", uint64_t{2} << 30);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_TRUE(server.ResultFiles().empty());
}

TEST(WorkerService, FirstMessageMustBeTheHeader) {
  TestServer server;
  const Leased l = CreateAndLease(server);
  grpc::ClientContext ctx;
  v1::CompleteJobResponse resp;
  auto writer = server.worker().CompleteJob(&ctx, &resp);
  v1::CompleteJobChunk data;
  data.set_data("hello");
  writer->Write(data);
  writer->WritesDone();
  const grpc::Status s = writer->Finish();
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("header"), std::string::npos);
}

TEST(WorkerService, LeaseLostDuringUploadRemovesTheFile) {
  test::TestServerOptions options;
  options.lease = 300ms;
  options.run_reaper = true;
  TestServer server(options);
  const Leased l = CreateAndLease(server);
  const std::string bytes = ResultFileBytes(server.dir(), l.job.id(), SmallResults());

  grpc::ClientContext ctx;
  v1::CompleteJobResponse resp;
  auto writer = server.worker().CompleteJob(&ctx, &resp);
  v1::CompleteJobChunk header;
  header.mutable_header()->set_worker_id("w1");
  header.mutable_header()->set_job_id(l.job.id());
  header.mutable_header()->set_lease_token(l.token);
  header.mutable_header()->set_file_size(bytes.size());
  ASSERT_TRUE(writer->Write(header));
  v1::CompleteJobChunk first;
  first.set_data(bytes.substr(0, 100));
  ASSERT_TRUE(writer->Write(first));
  // The worker stalls without heartbeating: the reaper re-queues the job.
  for (int i = 0; i < 100 && GetJob(server, l.job.id()).state() != v1::JOB_STATE_QUEUED; ++i) {
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_EQ(GetJob(server, l.job.id()).state(), v1::JOB_STATE_QUEUED);
  v1::CompleteJobChunk rest;
  rest.set_data(bytes.substr(100));
  writer->Write(rest);
  writer->WritesDone();
  const grpc::Status s = writer->Finish();
  EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << s.error_message();
  EXPECT_TRUE(server.ResultFiles().empty());
  const v1::Job job = GetJob(server, l.job.id());
  EXPECT_EQ(job.state(), v1::JOB_STATE_QUEUED);
  EXPECT_EQ(job.result_file(), "");
}

TEST(WorkerService, FailJobRecordsTheWorkersError) {
  TestServer server;
  const Leased l = CreateAndLease(server);
  Watcher watcher(server, l.job.id());
  grpc::ClientContext ctx;
  v1::FailJobRequest req;
  req.set_worker_id("w1");
  req.set_job_id(l.job.id());
  req.set_lease_token(l.token);
  req.mutable_error()->set_code(9);  // FAILED_PRECONDITION
  req.mutable_error()->set_message("time step 1e-2 s exceeds the contact time; use <= 1e-4 s");
  v1::FailJobResponse resp;
  ASSERT_GRPC_OK(server.worker().FailJob(&ctx, req, &resp));
  const v1::Job job = GetJob(server, l.job.id());
  EXPECT_EQ(job.state(), v1::JOB_STATE_FAILED);
  EXPECT_EQ(job.error().code(), 9);
  EXPECT_EQ(job.error().message(), req.error().message());
  ASSERT_TRUE(watcher.WaitDone());
  EXPECT_EQ(watcher.updates().back().state(), v1::JOB_STATE_FAILED);
  // Stale now.
  grpc::ClientContext ctx2;
  EXPECT_EQ(server.worker().FailJob(&ctx2, req, &resp).error_code(), grpc::StatusCode::FAILED_PRECONDITION);
}

TEST(WorkerService, CancelOfARunningJobReachesTheWorker) {
  TestServer server;
  const Leased l = CreateAndLease(server);
  {
    v1::Job job;
    ASSERT_GRPC_OK(server.Cancel(l.job.id(), &job));
    EXPECT_EQ(job.state(), v1::JOB_STATE_RUNNING);
    EXPECT_TRUE(job.cancel_requested());
  }
  v1::HeartbeatResponse hb;
  ASSERT_GRPC_OK(Heartbeat(server, l, v1::JOB_STAGE_SIMULATING, 0.3, &hb));
  EXPECT_TRUE(hb.cancel_requested());
  grpc::ClientContext ctx;
  v1::FailJobRequest req;
  req.set_worker_id("w1");
  req.set_job_id(l.job.id());
  req.set_lease_token(l.token);
  req.set_cancelled(true);
  v1::FailJobResponse resp;
  ASSERT_GRPC_OK(server.worker().FailJob(&ctx, req, &resp));
  EXPECT_EQ(GetJob(server, l.job.id()).state(), v1::JOB_STATE_CANCELLED);
}

TEST(WorkerService, HeartbeatChecksItsFields) {
  TestServer server;
  const Leased l = CreateAndLease(server);
  v1::HeartbeatResponse hb;
  EXPECT_EQ(Heartbeat(server, l, v1::JOB_STAGE_DONE, 0.5, &hb).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(Heartbeat(server, l, v1::JOB_STAGE_SIMULATING, std::nan(""), &hb).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  // Unreported stage keeps the current one; fractions are clamped.
  ASSERT_GRPC_OK(Heartbeat(server, l, v1::JOB_STAGE_SIMULATING, 0.2, &hb));
  ASSERT_GRPC_OK(Heartbeat(server, l, v1::JOB_STAGE_UNSPECIFIED, 1.0000001, &hb));
  const v1::Job job = GetJob(server, l.job.id());
  EXPECT_EQ(job.stage(), v1::JOB_STAGE_SIMULATING);
  EXPECT_EQ(job.progress().fraction(), 1.0);
  Leased stale = l;
  stale.token = "ffffffffffffffffffffffffffffffff";
  EXPECT_EQ(Heartbeat(server, stale, v1::JOB_STAGE_SIMULATING, 0.5, &hb).error_code(),
            grpc::StatusCode::FAILED_PRECONDITION);
}

TEST(WorkerService, LostLeaseIsReleasedByTheReaper) {
  test::TestServerOptions options;
  options.lease = 200ms;
  options.run_reaper = true;
  TestServer server(options);
  const Leased first = CreateAndLease(server);
  Watcher watcher(server, first.job.id());
  ASSERT_TRUE(watcher.WaitFor([](const v1::Job& j) { return j.state() == v1::JOB_STATE_QUEUED; }));
  v1::LeaseJobResponse again;
  ASSERT_GRPC_OK(server.Lease("w2", &again));
  ASSERT_TRUE(again.leased());
  EXPECT_EQ(again.job().id(), first.job.id());
  EXPECT_EQ(again.job().attempts(), 2);
  EXPECT_NE(again.lease_token(), first.token);
}

}  // namespace
}  // namespace sorter::server
