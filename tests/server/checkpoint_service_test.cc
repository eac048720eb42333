// The checkpoint service (server/checkpoint_service.h, docs/checkpoints.md) over real gRPC
// (in-process channel) and a real SQLite store: lease fencing on upload and download (a
// stale token writes and reads nothing), the checksum (required, and checked against the
// bytes), and a checkpoint's life (stored, downloaded bit for bit, deleted with its job).
#include "server/checkpoint_service.h"

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "storage/checkpoint_file.h"
#include "storage/job_store.h"
#include "tests/common/temp_dir.h"

namespace sorter::server {
namespace {

constexpr int64_t kLeaseUs = 10'000'000;

class CheckpointServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(storage::OpenSqliteJobStore(dir_.File("jobs.db"), &store_).ok());
    CheckpointServiceOptions options;
    options.checkpoints_dir = dir_.File("checkpoints");
    options.max_checkpoint_bytes = 1 << 20;
    service_ = std::make_unique<CheckpointServiceImpl>(store_.get(), options);
    grpc::ServerBuilder builder;
    builder.RegisterService(service_.get());
    server_ = builder.BuildAndStart();
    stub_ = v1::CheckpointService::NewStub(server_->InProcessChannel(grpc::ChannelArguments()));
    storage::NewJob job;
    job.tenant = "t";
    job.kind = "sorting";
    job.spec = "x";
    storage::JobRecord record;
    bool created = false;
    ASSERT_TRUE(store_->Create(job, 1, &record, &created).ok());
    std::optional<storage::JobRecord> leased;
    ASSERT_TRUE(store_->LeaseNext("w", kLeaseUs, 2, &leased).ok());
    ASSERT_TRUE(leased.has_value());
    job_ = *leased;
  }
  void TearDown() override { server_->Shutdown(); }

  // Uploads `state` in two chunks with the given token and checksum.
  grpc::Status Upload(const std::string& token, const std::string& state, uint64_t checksum) {
    grpc::ClientContext ctx;
    v1::UploadCheckpointResponse resp;
    auto writer = stub_->UploadCheckpoint(&ctx, &resp);
    v1::CheckpointChunk header;
    v1::CheckpointHeader* h = header.mutable_header();
    h->set_worker_id("w");
    h->set_job_id(job_.id);
    h->set_lease_token(token);
    h->set_size(state.size());
    h->set_simulated_time(0.25);
    h->set_engine_version("test");
    h->set_checksum(checksum);
    h->set_state_format_version(1);
    writer->Write(header);
    const size_t half = state.size() / 2;
    for (const std::string& part : {state.substr(0, half), state.substr(half)}) {
      v1::CheckpointChunk chunk;
      chunk.set_data(part);
      writer->Write(chunk);
    }
    writer->WritesDone();
    return writer->Finish();
  }
  grpc::Status Download(const std::string& token, v1::CheckpointHeader* header, std::string* state) {
    v1::DownloadCheckpointRequest req;
    req.set_worker_id("w");
    req.set_job_id(job_.id);
    req.set_lease_token(token);
    grpc::ClientContext ctx;
    auto reader = stub_->DownloadCheckpoint(&ctx, req);
    v1::CheckpointChunk chunk;
    state->clear();
    while (reader->Read(&chunk)) {
      if (chunk.has_header()) {
        *header = chunk.header();
      } else {
        *state += chunk.data();
      }
    }
    return reader->Finish();
  }

  test_util::TempDir dir_;
  std::unique_ptr<storage::JobStore> store_;
  std::unique_ptr<CheckpointServiceImpl> service_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<v1::CheckpointService::Stub> stub_;
  storage::JobRecord job_;
};

const std::string kState = std::string("state bytes of a run, ") + std::string(3000, 'z');

TEST_F(CheckpointServiceTest, AStoredCheckpointDownloadsBitForBitAndGoesWithItsJob) {
  ASSERT_TRUE(Upload(job_.lease_token, kState, storage::CheckpointChecksum(kState)).ok());
  EXPECT_TRUE(service_->Has(job_.id));
  v1::CheckpointHeader header;
  std::string state;
  const grpc::Status st = Download(job_.lease_token, &header, &state);
  ASSERT_TRUE(st.ok()) << st.error_message();
  EXPECT_EQ(state, kState);
  EXPECT_EQ(header.checksum(), storage::CheckpointChecksum(kState));
  EXPECT_EQ(header.attempt(), job_.attempts);
  EXPECT_DOUBLE_EQ(header.simulated_time(), 0.25);
  ASSERT_TRUE(store_->Complete(job_.id, job_.lease_token, "r.h5", 3).ok());
  service_->OnJobFinished(job_.id);
  EXPECT_FALSE(service_->Has(job_.id));
}

TEST_F(CheckpointServiceTest, AStaleLeaseTokenWritesAndReadsNothing) {
  const grpc::Status up = Upload("not-the-token", kState, storage::CheckpointChecksum(kState));
  EXPECT_EQ(up.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << up.error_message();
  EXPECT_FALSE(service_->Has(job_.id));
  ASSERT_TRUE(Upload(job_.lease_token, kState, storage::CheckpointChecksum(kState)).ok());
  v1::CheckpointHeader header;
  std::string state;
  EXPECT_EQ(Download("not-the-token", &header, &state).error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_TRUE(state.empty());
  // The lease lapses: the old holder can neither overwrite nor read it any more.
  std::vector<std::string> expired;
  ASSERT_TRUE(store_->ExpireLeases(job_.lease_expire_us + 1, &expired).ok());
  EXPECT_EQ(Upload(job_.lease_token, "other", storage::CheckpointChecksum("other")).error_code(),
            grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(Download(job_.lease_token, &header, &state).error_code(), grpc::StatusCode::FAILED_PRECONDITION);
}

TEST_F(CheckpointServiceTest, TheChecksumIsRequiredAndChecked) {
  const grpc::Status wrong = Upload(job_.lease_token, kState, storage::CheckpointChecksum(kState) ^ 1);
  EXPECT_EQ(wrong.error_code(), grpc::StatusCode::DATA_LOSS) << wrong.error_message();
  const grpc::Status none = Upload(job_.lease_token, kState, 0);
  EXPECT_EQ(none.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << none.error_message();
  EXPECT_NE(none.error_message().find("checksum"), std::string::npos) << none.error_message();
  EXPECT_FALSE(service_->Has(job_.id));
}

}  // namespace
}  // namespace sorter::server
